"""Checking many laws: the settings in one place, in parallel processes, as they finish.

:class:`Settings` holds every option that can change a verdict, and says them in words
(``rs laws``, ``docs/laws.md`` and ``make demo`` print them beside their counts).
:func:`check_laws` checks laws in ``jobs`` worker processes (each law is independent;
each worker keeps its own cache of explored terms), calls ``on_result`` as each law is
decided, with an estimate of the time the rest will take, and returns the results in
the order of the laws.  Interrupted (Ctrl-C), it stops the workers and raises
:class:`Interrupted` carrying the laws decided so far.

Examples
--------
>>> from .laws import find_law
>>> settings = Settings(tier="quick", equivalences=("strong",), limit=4)
>>> settings.describe()
'tier quick, strong, timed, at most 4 instances per tier, 3000 states per side, 60 CPU s per law'
>>> [r.verdicts["strong"].verdict for r in check_laws([find_law("net-comm")], settings)]
['equal']
"""

from __future__ import annotations

import os
import signal
import time
from collections.abc import Callable, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from dataclasses import dataclass

from .checker import EQUIVALENCE_ORDER, LawResult, _Explorer, check_law
from .laws import Law, find_law

__all__ = ["Interrupted", "Progress", "Settings", "available_cores", "check_laws"]


@dataclass(frozen=True)
class Settings:
    """Every option of the law checker that can change a verdict."""

    tier: str = "full"
    equivalences: tuple[str, ...] = EQUIVALENCE_ORDER
    timed: bool = True
    max_states: int = 3_000
    limit: int = 120
    budget: float = 60.0
    seed: int = 0

    def describe(self) -> str:
        return (f"tier {self.tier}, {'/'.join(self.equivalences)}, "
                f"{'timed' if self.timed else 'untimed'}, at most {self.limit} instances "
                f"per tier, {self.max_states} states per side, {self.budget:g} CPU s per law")

    def command(self) -> str:
        """The ``rs laws`` options that give these settings."""
        parts = ["rs laws"]
        defaults = Settings()
        if self.tier != defaults.tier:
            parts.append(f"--tier {self.tier}")
        if self.equivalences != defaults.equivalences:
            parts.append("--equiv " + " ".join(self.equivalences))
        if not self.timed:
            parts.append("--untimed")
        for flag, value, default in (("--max-states", self.max_states, defaults.max_states),
                                     ("--limit", self.limit, defaults.limit),
                                     ("--budget", self.budget, defaults.budget)):
            if value != default:
                parts.append(f"{flag} {value:g}")
        return " ".join(parts)


@dataclass(frozen=True)
class Progress:
    """What ``on_result`` is told after each law."""

    done: int
    total: int
    elapsed: float
    #: the time the rest should take at the rate so far (None before the first law)
    remaining: float | None
    #: a bound on the CPU seconds the rest can take: each law stops at its budget
    #: (the laws left, in rounds of ``jobs`` processes, times the budget)
    at_most: float = 0.0


class Interrupted(Exception):
    """Checking was interrupted; ``results`` are the laws decided before."""

    def __init__(self, results: list[LawResult]) -> None:
        super().__init__(f"interrupted after {len(results)} laws")
        self.results = results


def available_cores() -> int:
    """The CPUs this process may run on."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover (not Linux)
        return max(1, os.cpu_count() or 1)


_EXPLORER: _Explorer | None = None


def _quiet_worker() -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the parent handles Ctrl-C


def _check_one(name: str, settings: Settings) -> LawResult:
    global _EXPLORER
    if _EXPLORER is None or (_EXPLORER.timed, _EXPLORER.max_states) != (
            settings.timed, settings.max_states):
        _EXPLORER = _Explorer(settings.timed, settings.max_states)
    return check_law(find_law(name), settings.equivalences, tier=settings.tier,
                     timed=settings.timed, max_states=settings.max_states,
                     limit=settings.limit, budget=settings.budget, seed=settings.seed,
                     explorer=_EXPLORER)


def _stop(pool: ProcessPoolExecutor) -> None:
    """Stop the workers now (they may be in the middle of a law)."""
    processes = list((getattr(pool, "_processes", None) or {}).values())
    pool.shutdown(wait=False, cancel_futures=True)
    for proc in processes:
        if proc.is_alive():
            proc.terminate()
    for proc in processes:
        proc.join(timeout=5)


def check_laws(laws: Sequence[Law], settings: Settings, *, jobs: int = 1,
               on_result: Callable[[LawResult, Progress], None] | None = None
               ) -> list[LawResult]:
    """Check ``laws`` with ``settings`` in ``jobs`` processes (1: in this process)."""
    began = time.perf_counter()
    done: dict[str, LawResult] = {}

    def record(result: LawResult) -> None:
        done[result.law.name] = result
        if on_result is not None:
            elapsed = time.perf_counter() - began
            left = len(laws) - len(done)
            rounds = -(-left // max(1, min(jobs, len(laws))))
            on_result(result, Progress(len(done), len(laws), elapsed,
                                       elapsed / len(done) * left,
                                       rounds * settings.budget))

    def ordered() -> list[LawResult]:
        return [done[law.name] for law in laws if law.name in done]

    try:
        if jobs <= 1 or len(laws) <= 1:
            for law in laws:
                record(_check_one(law.name, settings))
            return ordered()
        pool = ProcessPoolExecutor(max_workers=min(jobs, len(laws)), initializer=_quiet_worker)
        try:
            pending: set[Future[LawResult]] = {
                pool.submit(_check_one, law.name, settings) for law in laws}
            while pending:
                finished, pending = wait(pending, return_when=FIRST_COMPLETED)
                for future in finished:
                    record(future.result())
        except BaseException:
            _stop(pool)
            raise
        pool.shutdown(wait=True)
    except KeyboardInterrupt:
        raise Interrupted(ordered()) from None
    return ordered()
