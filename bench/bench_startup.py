"""Benchmark of what a user waits for on every command: ``rs`` from process start to exit.

Each figure is a fresh process, from ``fork`` to exit, as a shell runs it: ``rs --help``
and ``rs check`` of a small file (``examples/closed.rs``, 17 definitions), against the
target of 0.2 s.  The peers, measured in the same run: the interpreter alone (``python
-c pass``, the floor no command can go below) and what the command line loaded before
it imported per command (every command module, hence numpy, the engines and lark with
its grammar analysis; ``python -c 'import robotschemas.cli.<every module>'`` and a
parse).  Bytecode is cached, as after any first run (the environment variable
``PYTHONDONTWRITEBYTECODE`` is removed for the children, and one untimed run writes the
caches).

Figures: the median of ``--repeat`` runs (default 9) of wall time and of CPU time (user
+ system of the child); the verdict is on CPU time, as the other benchmarks' are, since
other work on a shared machine stretches wall time (both are printed).

Run with ``python -m bench --only startup`` (``--repeat``, ``--target``).
"""

from __future__ import annotations

import argparse
import os
import resource
import statistics
import subprocess
import sys
import time
from pathlib import Path

TARGET_SECONDS = 0.2
ROOT = Path(__file__).resolve().parents[1]
SMALL = ROOT / "examples" / "closed.rs"
EAGER = ("import robotschemas.cli.main, robotschemas.cli.syntax_cmds, "
         "robotschemas.cli.semantics_cmds, robotschemas.cli.equivalence_cmds, "
         "robotschemas.cli.algebra_cmds, robotschemas.cli.kernel_cmds, numpy, rich.console; "
         "from robotschemas.syntax.parser import _parser; _parser()")


def commands() -> list[tuple[str, list[str]]]:
    """(what, argv) of every figure, peers first."""
    py = sys.executable
    rs = [py, "-m", "robotschemas.cli.main"]
    return [
        ("python -c pass (the floor)", [py, "-c", "pass"]),
        ("everything, as before (peer)", [py, "-c", EAGER]),
        ("rs --help", [*rs, "--help"]),
        (f"rs check {SMALL.name}", [*rs, "check", str(SMALL)]),
    ]


def _one(argv: list[str], env: dict[str, str]) -> tuple[float, float]:
    """Wall and CPU seconds of one run of ``argv`` (which must exit 0)."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    began = time.perf_counter()
    done = subprocess.run(argv, env=env, stdout=subprocess.DEVNULL,
                          stderr=subprocess.PIPE, timeout=120, check=False)
    wall = time.perf_counter() - began
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if done.returncode != 0:
        raise SystemExit(f"bench_startup: {' '.join(argv)} failed: "
                         f"{done.stderr.decode(errors='replace').strip()}")
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu


def measure(repeat: int) -> list[tuple[str, float, float]]:
    """(what, median wall s, median CPU s) per command."""
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    out = []
    for what, argv in commands():
        _one(argv, env)  # writes the bytecode caches; not timed
        runs = [_one(argv, env) for _ in range(repeat)]
        out.append((what, statistics.median(r[0] for r in runs),
                    statistics.median(r[1] for r in runs)))
    return out


def main(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(prog="python -m bench --only startup")
    ap.add_argument("--repeat", type=int, default=9, help="runs per figure (median)")
    ap.add_argument("--target", type=float, default=TARGET_SECONDS,
                    help="seconds from start to exit that PASS")
    args = ap.parse_args(argv)
    rows = measure(args.repeat)
    print(f"startup benchmark: process start to exit, median of {args.repeat}; load "
          f"average {os.getloadavg()[0]:.2f}")
    floor = rows[0][2]
    eager = rows[1][2]
    for what, wall, cpu in rows:
        print(f"  {what:32s} {wall * 1000:7.0f} ms wall {cpu * 1000:7.0f} ms CPU   "
              f"{cpu / floor:5.1f}x the floor, {eager / cpu:5.1f}x faster than everything")
    for what, _, cpu in rows[2:]:
        verdict = "PASS" if cpu <= args.target else "MISS"
        print(f"{verdict}: {what} takes {cpu * 1000:.0f} ms of CPU time (target "
              f"{args.target * 1000:.0f} ms)")
    return 0
