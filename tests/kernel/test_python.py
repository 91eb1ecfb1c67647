"""Basic schemas in Python: declaration, ports, clock, results, ending, exceptions."""

from __future__ import annotations

import asyncio

import pytest

from robotschemas.errors import RSError, RSStaticError
from robotschemas.kernel import environment, load_schemas, run, schema, world

from .helpers import assert_conforms, assert_each_instance_ends_once, created, events


@schema("Echo(a)(b)")
async def echo(ctx):
    while True:
        v = await ctx.read("a")
        await ctx.sleep(1)
        await ctx.write("b", v + 1)


@schema("Wait[n] <r>")
async def wait(ctx, n):
    for i in range(n):
        ctx.results["r"] = i
        await ctx.sleep(1)
    return {"r": n}


@schema("Boom[when]")
async def boom(ctx, when):
    await ctx.sleep(when)
    raise ValueError("kaboom")


@schema("Quit")
async def quit_(ctx):
    await ctx.sleep(2)
    ctx.abort("enough")


@schema("Hold")
async def hold(ctx):
    try:
        await asyncio.Event().wait()
    finally:
        ctx.world.append(("released", ctx.now))


@world
def notebook(rng):
    return []


ALL = [echo, wait, boom, quit_, hold, notebook]
SRC = """port a, b: 0..9
schema Echo(a)(b)
schema Wait[n] <r: 0..9>
schema Boom[when]
schema Quit
schema Hold
"""


def go(term: str, **options):
    return run(SRC, term=term, schemas=load_schemas(ALL), **options)


def test_the_decorator_forms() -> None:
    assert (echo.name, echo.ins, echo.outs) == ("Echo", ("a",), ("b",))
    assert (wait.params, wait.results) == (("n",), ("r",))

    @schema(name="Grip", params=("f",), results=("g",))
    async def grip(ctx, f):
        pass

    assert grip.signature() == "Grip[f] <g>"

    @schema
    async def Beep(ctx):
        pass

    assert Beep.name == "Beep"


async def hold_for_one(ctx: object) -> None:
    return None


def test_bad_declarations_are_refused_early() -> None:
    with pytest.raises(TypeError, match="async"):
        schema("X")(lambda ctx: None)  # type: ignore[arg-type, return-value]
    with pytest.raises(ValueError, match="bad schema signature"):
        schema("X(a)(b)(c)")
    # one port list is the inputs, as in a schema declaration
    only_ins = schema("X(a)")(hold_for_one)
    assert (only_ins.ins, only_ins.outs) == (("a",), ())
    with pytest.raises(TypeError, match="no argument named 'n'"):
        @schema("Y[n]")
        async def y(ctx):
            pass


def test_ports_and_clock() -> None:
    r = go("Echo ## (OUT[a, 1] ; IN[b]<v>)")
    # IN[b] reads Echo's output written one time unit after it read a
    assert r.time == 1.0 and r.bindings == {"v": 2}
    assert_each_instance_ends_once(r)


def test_results_are_set_by_the_schema_and_survive_a_kill() -> None:
    r = go("Wait[3]<r>")
    assert (r.status, r.time, r.bindings) == ("ok", 3.0, {"r": 3})
    r = go("DELAY[2] ## Wait[9]<r>")
    assert r.bindings == {"r": 1}  # set at t=1; at t=2 the kill comes first
    (w,) = created(r, "Wait")
    end = next(e for e in events(r, "end") if e["id"] == w["id"])
    assert end["cause"] == "killed"


def test_an_exception_ends_the_instance_abort_and_never_stops_the_kernel() -> None:
    r = go("(Boom[1] ; DELAY[2]) # DELAY[10]")
    assert (r.status, r.time) == ("ok", 3.0)
    (err,) = events(r, "error")
    assert err["message"] == "ValueError: kaboom"
    assert 'raise ValueError("kaboom")' in err["traceback"]
    (b,) = created(r, "Boom")
    assert [e["cause"] for e in events(r, "end") if e["id"] == b["id"]] == ["error"]


def test_abort_ends_the_instance_abort_without_an_error() -> None:
    r = go("Quit : NULL")
    assert (r.status, r.time, r.errors) == ("abort", 2.0, [])
    assert [e["message"] for e in events(r, "note")] == ["abort: enough"]


def test_a_killed_schema_is_cancelled_and_cleans_up() -> None:
    r = go("DELAY[4] ## Hold")
    assert r.world == [("released", 4.0)]
    assert r.tasks_created == 1 and r.tasks_alive == 0


def test_ports_refuse_a_dead_instance_and_unknown_ports() -> None:
    @schema("Bad(a)(b)")
    async def bad(ctx):
        await ctx.read("nope")

    r = run("port a, b\nschema Bad(a)(b)", term="Bad", schemas=[bad])
    assert r.status == "abort"
    assert "has no input port 'nope'" in r.errors[0]["message"]


def test_values_must_be_rs_values() -> None:
    @schema("Odd()(b)")
    async def odd(ctx):
        await ctx.write("b", [1, 2])

    r = run("port b\nschema Odd()(b)", term="Odd", schemas=[odd])
    assert r.status == "abort" and "RS values" in r.errors[0]["message"]


def test_unimplemented_schemas_are_reported_before_the_run() -> None:
    with pytest.raises(RSStaticError) as err:
        run(SRC, term="(Echo, Hold)", schemas=[echo])
    (d,) = err.value.diagnostics
    assert "'Hold' is declared but implemented nowhere" in d.message
    assert d.span.line == 6


def test_a_python_schema_must_match_its_declaration() -> None:
    @schema("Echo(a)()")
    async def other(ctx):
        pass

    with pytest.raises(RSStaticError, match="does not match the declaration of 'Echo'"):
        run(SRC, term="Echo", schemas=[other])


def test_schemas_load_from_a_file(tmp_path) -> None:
    f = tmp_path / "mine.py"
    f.write_text("from robotschemas.kernel import schema\n"
                 "@schema('Hold')\nasync def hold(ctx):\n    await ctx.sleep(3)\n")
    r = run("schema Hold", term="Hold", schemas=str(f))
    assert (r.status, r.time) == ("ok", 3.0)
    bad = tmp_path / "bad.py"
    bad.write_text("x = 1 / 0\n")
    with pytest.raises(RSError, match=r"ZeroDivisionError: division by zero \(line 1\)"):
        load_schemas(str(bad))


def test_a_schema_files_folder_never_shadows_other_modules(tmp_path) -> None:
    import sys

    # modules beside the schema file named like the standard library and robotschemas
    (tmp_path / "random.py").write_text("raise ImportError('the shadow random.py')\n")
    (tmp_path / "robotschemas.py").write_text("raise ImportError('the shadow package')\n")
    (tmp_path / "helper_of_mine.py").write_text("DELAY = 3\n")
    f = tmp_path / "mine.py"
    f.write_text("import random\nimport robotschemas.kernel\nimport helper_of_mine\n"
                 "from robotschemas.kernel import schema\n"
                 "@schema('Hold')\nasync def hold(ctx):\n"
                 "    await ctx.sleep(helper_of_mine.DELAY + random.random() * 0)\n")
    saved = sys.modules.pop("random")
    try:  # not imported yet: `import random` searches the path, and must find the real one
        r = run("schema Hold", term="Hold", schemas=str(f))
        assert sys.modules["random"].__file__ != str(tmp_path / "random.py")
    finally:
        sys.modules["random"] = saved
        sys.modules.pop("helper_of_mine", None)
    assert (r.status, r.time) == ("ok", 3.0)
    assert str(tmp_path) not in sys.path


def test_environment_writes_inputs_and_reads_outputs() -> None:
    seen = []

    @environment
    async def person(env):
        await env.sleep_until(2)
        await env.write("a", 4)
        seen.append((await env.read("b"), env.now))

    r = run(SRC, term="Echo # DELAY[10]", schemas=[echo, person])
    assert seen == [(5, 3.0)]
    assert r.outputs == [{"port": "b", "value": 5, "time": 3.0}]
    assert [(e["port"], e["value"], e["t"]) for e in events(r, "input")] == [("a", 4, 2.0)]
    assert_conforms(r, SRC)


def test_an_error_in_the_environment_is_recorded() -> None:
    @environment
    async def clumsy(env):
        await env.write("nope", 1)

    r = run(SRC, term="DELAY[1]", schemas=[clumsy])
    assert r.status == "ok" and "has no input port 'nope'" in r.errors[0]["message"]


def test_a_python_run_conforms_to_the_abstract_semantics() -> None:
    r = go("(IN[a]<v> : Wait[v]<r>) # DELAY[6]", inputs=["a=3@1"])
    assert (r.status, r.time) == ("ok", 4.0)
    assert_conforms(r, SRC)


@schema("Work <r>")
async def _work(ctx):
    import time

    r = await asyncio.to_thread(lambda: (time.sleep(0.05), 42)[1])
    await ctx.sleep(2)
    return {"r": r}


@pytest.mark.parametrize("realtime", [False, True])
def test_a_schema_waiting_for_a_thread_is_not_stuck(realtime: bool) -> None:
    # a driver call in a thread (asyncio.to_thread) is work in progress, not a wait on
    # the kernel: the run is not idle, and virtual time does not jump past it
    r = run("schema Work <r>\nP = Work<r> ; DELAY[1]\n", term="Work<r> ; DELAY[1]",
            schemas=[_work], realtime=realtime, time_scale=0.01)
    assert r.status == "ok"
    assert r.bindings == {"r": 42}
    if not realtime:
        assert r.time == 3.0


@schema("Counter[upto]()(n) <total>")
class Counter:
    """A schema as a class: each instance has its own object and state."""

    def __init__(self) -> None:
        self.count = 0

    async def run(self, ctx, upto):  # type: ignore[no-untyped-def]
        while self.count < upto:
            self.count += 1
            await ctx.write("n", self.count)
        return {"total": self.count}


def test_a_schema_can_be_a_class_with_one_object_per_instance() -> None:
    assert (Counter.name, Counter.params, Counter.outs) == ("Counter", ("upto",), ("n",))
    src = "port n\nschema Counter[upto]()(n) <total>\n"
    r = run(src, term="Counter[2]<t> ; Counter[3]<u>", schemas=[Counter])
    assert r.status == "ok" and r.bindings == {"t": 2, "u": 3}
    # the second instance counts from 1 again: a fresh object
    assert [o["value"] for o in r.outputs] == [1, 2, 1, 2, 3]
    with pytest.raises(TypeError, match="async def run"):
        schema("Bad")(type("Bad", (), {"run": lambda self, ctx: None}))


def test_an_unused_python_schema_is_warned_about() -> None:
    @schema("Ghost")
    async def ghost(ctx):  # type: ignore[no-untyped-def]
        pass

    @schema("Pair")
    async def pair(ctx):  # type: ignore[no-untyped-def]
        pass

    r = run("Pair = NULL\n", "Pair", schemas=[ghost, pair])
    assert r.status == "ok"
    assert any("'Ghost'" in w and "declared nowhere" in w for w in r.warnings)
    assert any("'Pair' is defined in RS" in w for w in r.warnings)
