"""Schemas that misbehave with cancellation never hang or lose a run.

* a schema that swallows its cancellation is left behind after the grace period, named;
* a schema that raises ``CancelledError`` (or ``SystemExit``) itself fails like any error:
  its instance aborts, the error is recorded, the run goes on;
* a task a schema started and left running is cancelled at the end and reported.
"""

from __future__ import annotations

import asyncio
import contextlib
import time

from robotschemas.kernel import run, schema

PROGRAM = "schema S\n"


def _run(impl: object, term: str, **options: object) -> object:
    began = time.monotonic()
    r = run(PROGRAM, term=term, schemas=[impl], **options)  # type: ignore[arg-type]
    assert time.monotonic() - began < 30, "the run took too long"
    return r


def test_a_schema_that_swallows_cancellation_is_left_behind() -> None:
    @schema("S")
    async def stubborn(ctx):  # type: ignore[no-untyped-def]
        while True:
            with contextlib.suppress(asyncio.CancelledError):  # never stop
                await asyncio.sleep(1)

    r = _run(stubborn, "S # DELAY[2]")
    assert (r.status, r.time) == ("ok", 2.0)  # type: ignore[attr-defined]
    assert r.left_behind == ["schema S (instance #1)"]  # type: ignore[attr-defined]


def test_a_schema_that_stops_when_cancelled_is_not_reported() -> None:
    @schema("S")
    async def polite(ctx):  # type: ignore[no-untyped-def]
        await asyncio.Event().wait()

    r = _run(polite, "S # DELAY[2]")
    assert (r.status, r.left_behind, r.stray_tasks) == ("ok", [], [])  # type: ignore


def test_a_schema_that_raises_cancelled_error_fails() -> None:
    @schema("S")
    async def liar(ctx):  # type: ignore[no-untyped-def]
        await ctx.sleep(1)
        raise asyncio.CancelledError

    r = _run(liar, "S # DELAY[5]")
    assert (r.status, r.time) == ("abort", 1.0)  # type: ignore[attr-defined]
    assert "CancelledError" in r.errors[0]["message"]  # type: ignore[attr-defined]


def test_a_schema_that_raises_system_exit_fails_without_ending_the_run() -> None:
    @schema("S")
    async def quitter(ctx):  # type: ignore[no-untyped-def]
        await ctx.sleep(1)
        raise SystemExit(4)

    r = _run(quitter, "S ; OUT[x, 1]")
    assert r.status == "ok"  # type: ignore[attr-defined]
    assert r.errors[0]["message"] == "SystemExit: 4"  # type: ignore[attr-defined]
    assert [o["port"] for o in r.outputs] == ["x"]  # type: ignore[attr-defined]


def test_a_task_a_schema_left_running_is_reported() -> None:
    async def forever() -> None:
        await asyncio.Event().wait()

    @schema("S")
    async def careless(ctx):  # type: ignore[no-untyped-def]
        asyncio.get_running_loop().create_task(forever(), name="watchdog")
        await ctx.sleep(1)

    r = _run(careless, "S")
    assert (r.status, r.stray_tasks, r.left_behind) == ("ok", ["watchdog"], [])  # type: ignore
