"""Benchmark of the execution kernel, against py_trees doing the same work.

Figures (median of ``--repeat`` runs, default 3), each measured with the full trace on,
as ``rs run`` runs, per second of CPU time of this process (``time.process_time``; the
machine is shared, and the wall-clock figure is printed beside it):

* **transfers/s**: values through a pipeline of ``--relays`` relays
  ``R_i = IN[p_i]<v> :; OUT[p_i+1, v]`` (a network, so every transfer is a visible
  step), fed by a source automaton and drained by a counting sink;
* **instance cycles/s, ``:;``**: schema instances started and ended per second by the
  loop ``IN[a]<v> :; (NULL ; STOP)`` fed ``--values`` values;
* **instance cycles/s, ``::``**: the same with ``IN[a]<v> :: (DELAY[1] ; NULL)``: every
  value starts a copy, all copies run concurrently and end together at the next tick;
* **virtual time units/s**: the alarm clock (37), ``Repeater[5, 2]`` cancelled after
  ``--alarm-units`` units, as simulated time per wall second.

The peer is py_trees (installed into the running interpreter when missing): the same
pipeline as a parallel of relay behaviours over a blackboard dictionary, the loops as a
sequence of behaviours that start and end on every tick, the alarm clock as a tree ticked
once per time unit.  A ratio > 1 means the kernel does more of the same work per second.

Run with ``python -m bench --only kernel`` (options after ``--``).
"""

from __future__ import annotations

import argparse
import importlib
import statistics
import subprocess
import sys
import time
from collections.abc import Callable
from typing import Any

TARGET_TRANSFERS = 100_000
TARGET_CYCLES = 20_000


# ------------------------------------------------------------------ our plans

def pipeline_source(relays: int, n: int, idle: int = 0) -> str:
    """The relay pipeline; ``idle`` adds as many instances that wait all run long (half
    of them on a port nothing writes, half on a DELAY that ends long after the run)."""
    ports = ", ".join(f"p{i}" for i in range(relays + 1)) + (", z" if idle else "")
    rs = "\n".join(f"R{i} = IN[p{i - 1}]<v> :; OUT[p{i}, v]" for i in range(1, relays + 1))
    names = ", ".join(f"R{i}" for i in range(1, relays + 1))
    if idle:
        rs += "\nW[i] = IN[z]<v>\nD[i] = DELAY[1000000000]"
        names += "".join(f", W[{i}]" if i % 2 else f", D[{i}]" for i in range(idle))
    return f"""port {ports}
automaton Src[n]()(p0) {{ initial s[0]  ok done
    s[i] -> s[i + 1] when i < n : p0!1
    s[i] -> done when i >= n : tau }}
automaton Sink[n](p{relays})() {{ initial s[0]  ok done
    s[i] -> s[i + 1] when i < n : p{relays}?v
    s[i] -> done when i >= n : tau }}
{rs}
Pipe = Sink[{n}] ## (Src[{n}], {names})
"""


def loop_source(n: int, op: str) -> str:
    job = "(NULL ; STOP)" if op == ":;" else "(DELAY[1] ; NULL)"
    return f"""port a
automaton Src[n]()(a) {{ initial s[0]  ok done
    s[i] -> s[i + 1] when i < n : a!1
    s[i] -> done when i >= n : tau }}
Loop = (Src[{n}], IN[a]<v> {op} {job})
"""


ALARM = """
automaton Ring { initial on }
Repeater[t1, t2, cancel] = DELAY[cancel] # (DELAY[t1] :; (Ring # DELAY[t2]))
"""


Rates = tuple[float, float]  # (per CPU second, per wall second)


class _Stopwatch:
    """CPU time (``time.process_time``: this process only, so other work on a shared
    machine does not count) and wall time of one measured call."""

    def __enter__(self) -> _Stopwatch:
        self.c0, self.w0 = time.process_time(), time.perf_counter()
        return self

    def __exit__(self, *exc: object) -> None:
        self.cpu = max(time.process_time() - self.c0, 1e-9)
        self.wall = max(time.perf_counter() - self.w0, 1e-9)

    def rates(self, work: float) -> Rates:
        return work / self.cpu, work / self.wall


def _run(source: str, name: str, trace: bool = True) -> tuple[Any, _Stopwatch]:
    from robotschemas.kernel import run

    with _Stopwatch() as sw:
        r = run(source, name, max_instant_steps=10**12, trace=trace)
    return r, sw


def ours_transfers(relays: int, n: int, trace: bool = True, idle: int = 0) -> Rates:
    """Transfers per second; with the trace off they are counted as the full trace has
    them: ``relays + 1`` per value (checked against the values the sink took)."""
    r, sw = _run(pipeline_source(relays, n, idle), "Pipe", trace)
    if trace:
        moved = len(r.trace.of_kind("transfer"))
        assert moved == (relays + 1) * n, moved
    assert r.status == "ok", r.status
    return sw.rates((relays + 1) * n)


def ours_cycles(n: int, op: str) -> Rates:
    r, sw = _run(loop_source(n, op), "Loop")
    return sw.rates(sum(1 for e in r.trace.of_kind("end") if e["cause"] != "stopped"))


RSS_CHILD = """
import resource, sys, time
sys.path.insert(0, sys.argv[4])
from bench.bench_kernel import pipeline_source
from robotschemas.kernel import run
n, path = int(sys.argv[1]), sys.argv[2] if sys.argv[2] != "-" else None
cpu = time.process_time()
r = run(pipeline_source(10, n), "Pipe", max_instant_steps=10**12, trace_to=path)
cpu = time.process_time() - cpu
held = r if sys.argv[3] == "hold" else None  # the run in memory keeps its result
try:  # this process image's own peak (ru_maxrss keeps the parent's across exec)
    with open("/proc/self/status") as f:
        kb = next(int(line.split()[1]) for line in f if line.startswith("VmHWM:"))
except (OSError, StopIteration):
    kb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
print(len(r.trace), kb, cpu)
"""


def peak_rss(events: int, streamed: bool, folder: str) -> tuple[int, float, float]:
    """(events, peak RSS in MB, CPU seconds of the run) of a child process that runs
    the pipeline for about ``events`` events, streaming its trace to a file or holding
    it in memory."""
    import os

    n = max(1, events // 73)  # the 10-relay pipeline records 73 events per value
    path = os.path.join(folder, "t.jsonl") if streamed else "-"
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    out = subprocess.run([sys.executable, "-c", RSS_CHILD, str(n), path,
                          "-" if streamed else "hold", root],
                         check=True, capture_output=True, text=True, timeout=3600)
    got, kb, cpu = out.stdout.split()
    return int(got), int(kb) / 1024, float(cpu)


def ours_alarm(units: int) -> Rates:
    from robotschemas.kernel import run

    with _Stopwatch() as sw:
        r = run(ALARM, term=f"Repeater[5, 2, {units}]")
    return sw.rates(float(r.time))


# ------------------------------------------------------------------ py_trees peer

def ensure_py_trees() -> Any:
    try:
        return importlib.import_module("py_trees")
    except ImportError:
        print("installing py-trees into this interpreter ...", flush=True)
        subprocess.run([sys.executable, "-m", "pip", "install", "--quiet",
                        "--disable-pip-version-check", "py-trees"], check=True)
        importlib.invalidate_caches()
        return importlib.import_module("py_trees")


def trees_transfers(pt: Any, relays: int, n: int) -> Rates:
    """A parallel of relay behaviours moving values between one-slot buffers."""
    slots: list[Any] = [None] * (relays + 1)
    moved = [0]
    sent = [0]
    got = [0]
    status = pt.common.Status

    class Source(pt.behaviour.Behaviour):  # type: ignore[misc]
        def update(self) -> Any:
            if sent[0] < n and slots[0] is None:
                slots[0] = 1
                sent[0] += 1
            return status.RUNNING

    class Relay(pt.behaviour.Behaviour):  # type: ignore[misc]
        def __init__(self, i: int) -> None:
            super().__init__(f"R{i}")
            self.i = i

        def update(self) -> Any:
            i = self.i
            if slots[i - 1] is not None and slots[i] is None:
                slots[i], slots[i - 1] = slots[i - 1], None
                moved[0] += 1
            return status.RUNNING

    class Sink(pt.behaviour.Behaviour):  # type: ignore[misc]
        def update(self) -> Any:
            if slots[relays] is not None:
                slots[relays] = None
                got[0] += 1
            return status.SUCCESS if got[0] >= n else status.RUNNING

    children = [Sink("sink"), *(Relay(i) for i in range(relays, 0, -1)), Source("src")]
    root = pt.composites.Parallel("pipe", pt.common.ParallelPolicy.SuccessOnOne(), children)
    root.setup_with_descendants()
    with _Stopwatch() as sw:
        while root.status != status.SUCCESS:
            root.tick_once()
    return sw.rates(moved[0] + sent[0])


def trees_cycles(pt: Any, n: int) -> Rates:
    """A sequence of three behaviours, each initialised and terminated every tick."""
    status = pt.common.Status
    cycles = [0]

    class Job(pt.behaviour.Behaviour):  # type: ignore[misc]
        def initialise(self) -> None:
            cycles[0] += 1

        def update(self) -> Any:
            return status.SUCCESS

    root = pt.composites.Sequence("loop", False, [Job("in"), Job("null"), Job("stop")])
    root.setup_with_descendants()
    with _Stopwatch() as sw:
        for _ in range(n):
            root.tick_once()
    return sw.rates(cycles[0])


def trees_alarm(pt: Any, units: int) -> Rates:
    """The alarm clock ticked once per time unit: a sequence of a counter and a bell."""
    status = pt.common.Status
    clock = [0]

    class Clock(pt.behaviour.Behaviour):  # type: ignore[misc]
        def update(self) -> Any:
            clock[0] += 1
            return status.SUCCESS

    class Bell(pt.behaviour.Behaviour):  # type: ignore[misc]
        def update(self) -> Any:
            phase = clock[0] % 7
            return status.SUCCESS if phase >= 5 else status.RUNNING

    root = pt.composites.Sequence("alarm", False, [Clock("clock"), Bell("bell")])
    root.setup_with_descendants()
    with _Stopwatch() as sw:
        while clock[0] < units:
            root.tick_once()
    return sw.rates(clock[0])


# ---------------------------------------------------------------------- driver

def median_of(repeat: int, fn: Callable[[], Rates]) -> Rates:
    runs = [fn() for _ in range(repeat)]
    return (statistics.median(r[0] for r in runs), statistics.median(r[1] for r in runs))


def main(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(prog="bench_kernel", description=__doc__.split("\n")[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--relays", type=int, default=10)
    ap.add_argument("--values", type=int, default=20_000)
    ap.add_argument("--alarm-units", type=int, default=1_000_000)
    ap.add_argument("--idle", type=int, default=1_000,
                    help="idle instances beside one busy relay (default 1000)")
    ap.add_argument("--rss-events", type=int, default=100_000,
                    help="events of the peak-memory runs (default 100000; 1000000 for "
                    "the figure of docs/benchmarks.md)")
    ap.add_argument("--no-peer", action="store_true", help="skip py_trees")
    args = ap.parse_args(argv)
    # (measure, ours, absolute target, py_trees, target ratio, unit)
    rows: list[tuple[str, Rates, float | None, Rates | None, float | None, str]] = []
    pt = None if args.no_peer else ensure_py_trees()

    def add(what: str, ours: Callable[[], Rates], target: float | None,
            peer: Callable[[], Rates] | None, ratio: float | None, unit: str) -> None:
        value = median_of(args.repeat, ours)
        theirs = median_of(args.repeat, peer) if peer is not None else None
        rows.append((what, value, target, theirs, ratio, unit))

    n, relays = args.values, args.relays
    pipe_peer = (lambda: trees_transfers(pt, relays, n)) if pt else None
    loop_peer = (lambda: trees_cycles(pt, n)) if pt else None
    add(f"transfers, {relays}-relay pipeline", lambda: ours_transfers(relays, n),
        TARGET_TRANSFERS, pipe_peer, 1.0, "transfers/s")
    add("  the same, --trace off", lambda: ours_transfers(relays, n, trace=False),
        TARGET_TRANSFERS, pipe_peer, 3.0, "transfers/s")
    add("instance cycles, ':;' loop", lambda: ours_cycles(n, ":;"), TARGET_CYCLES,
        loop_peer, 2.0, "cycles/s")
    add("instance cycles, '::' fan-out", lambda: ours_cycles(n, "::"), TARGET_CYCLES,
        loop_peer, 2.0, "cycles/s")
    units = args.alarm_units
    add("virtual time, alarm clock (37)", lambda: ours_alarm(units), None,
        (lambda: trees_alarm(pt, min(units, 200_000))) if pt else None, None, "units/s")
    print(f"{'measure':34} {'robotschemas':>14} {'(wall)':>10} {'py_trees':>12} {'ratio':>7} "
          f"{'target':>7} {'verdict':>7}  unit")
    code = 0
    for what, (value, wall), target, theirs, ratio, unit in rows:
        if theirs is not None and ratio is not None:
            got = value / theirs[0]
            verdict, goal = ("PASS" if got >= ratio else "MISS"), f"{ratio:6.1f}x"
        elif target is not None:
            verdict, goal = ("PASS" if value >= target else "MISS"), f"{target:7,.0f}"
        else:
            verdict, goal = "", ""
        code = max(code, verdict == "MISS")
        shown = f"{value / theirs[0]:7.2f}" if theirs else "      -"
        print(f"{what:34} {value:14,.0f} {wall:10,.0f} {theirs[0] if theirs else 0:12,.0f} "
              f"{shown} {goal:>7} {verdict:>7}  {unit}")
    print(f"(median of {args.repeat} runs, per CPU second of this process; the wall-clock "
          "figure beside it; py_trees: the same work as behaviour ticks, also per CPU second; "
          "the target is a ratio to py_trees, or a rate without it)")
    code = max(code, idle_instances(args.repeat, n, args.idle))
    code = max(code, streamed_memory(args.rss_events))
    return code


def marginal_transfers(n: int, idle: int) -> Rates:
    """Transfers per second of one relay beyond a run's fixed costs (reading, checking
    and starting the plan, killing it at the end): the extra transfers of a run of
    ``3 n`` values over one of ``n``, per extra second."""
    short, long = _run(pipeline_source(1, n, idle), "Pipe")[1], \
        _run(pipeline_source(1, 3 * n, idle), "Pipe")[1]
    extra = 2 * 2 * n  # two transfers per value through one relay
    return (extra / max(long.cpu - short.cpu, 1e-9), extra / max(long.wall - short.wall, 1e-9))


def idle_instances(repeat: int, n: int, idle: int) -> int:
    """One busy relay alone, and beside ``idle`` instances that wait all run long: the
    cost of an event must not grow with the plan (target: at least 0.9 of the rate)."""
    runs = [(marginal_transfers(n, 0), marginal_transfers(n, idle)) for _ in range(repeat)]
    alone = statistics.median(a[0] for a, _ in runs), 0.0  # alternated: the same load
    crowd = statistics.median(c[0] for _, c in runs), 0.0
    ratio = crowd[0] / alone[0]
    verdict = "PASS" if ratio >= 0.9 else "MISS"
    print(f"one relay alone {alone[0]:,.0f} transfers/s; beside {idle:,} idle instances "
          f"{crowd[0]:,.0f} transfers/s; ratio {ratio:.2f} (target 0.90) {verdict} "
          "(per CPU second beyond the run's fixed costs)")
    return int(verdict == "MISS")


def streamed_memory(events: int) -> int:
    """Peak RSS of the pipeline run for ``events`` events with its trace streamed to a
    file (``--trace F``) and held in memory, each in a fresh child process, beside a
    child that runs one value (what the interpreter and the imports take)."""
    import tempfile

    with tempfile.TemporaryDirectory() as folder:
        base = peak_rss(1, False, folder)[1]
        got, streamed, cpu_streamed = peak_rss(events, True, folder)
        _, held, cpu_held = peak_rss(events, False, folder)
    print(f"peak RSS, {got:,} events: streamed {streamed:,.0f} MB ({cpu_streamed:.1f} s), "
          f"held in memory {held:,.0f} MB ({cpu_held:.1f} s); above a run of one value "
          f"({base:,.0f} MB): {streamed - base:,.0f} MB against {held - base:,.0f} MB")
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
