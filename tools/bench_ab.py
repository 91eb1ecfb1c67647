"""Compare the kernel and the explorer of two source trees, measured in the same run.

Usage: ``python tools/bench_ab.py BEFORE_SRC [AFTER_SRC] [--rounds R]``, where each
``*_SRC`` is a ``src`` folder (``git worktree add /tmp/before REV`` gives one of an
older revision; AFTER defaults to this checkout's).  Each round runs every case once
for each tree, alternating which goes first, each in a fresh process with that tree on
``PYTHONPATH``; the figures are per CPU second of that process (the machine is shared),
and the table gives the medians and the ratio after/before.  The cases are the kernel
benchmark's pipeline and loops and the explorer benchmark's families (the plans are
written by ``bench/bench_kernel.py`` and ``bench/bench_explore.py`` of this checkout, so
both trees run the same text).
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(HERE))

from bench.bench_explore import rs_alarm, rs_loops, rs_pipeline  # noqa: E402
from bench.bench_kernel import loop_source, pipeline_source  # noqa: E402

CHILD = r"""
import json, sys, time
kind, text, name, n = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4])
if kind == "kernel":
    from robotschemas.kernel import run
    t = time.process_time()
    r = run(text, name)
    cpu = time.process_time() - t
    print(json.dumps({"rate": n / cpu, "status": r.status, "events": r.events}))
else:
    try:
        from robotschemas.loader import explore_definition, explore_term
    except ImportError:
        from robotschemas.semantics.explore import explore_definition, explore_term
    t = time.process_time()
    if "[" in name:
        e = explore_term(text, name, max_states=10_000_000)
    else:
        e = explore_definition(text, name, max_states=10_000_000)
    cpu = time.process_time() - t
    print(json.dumps({"rate": e.lts.num_states / cpu, "states": e.lts.num_states}))
"""


def cases(values: int) -> list[tuple[str, str, str, str, int]]:
    """(label, kind, RS text, definition, work units)."""
    out = [("kernel pipeline, transfers/s", "kernel", pipeline_source(10, values), "Pipe",
            values * 11),
           ("kernel :; cycles/s", "kernel", loop_source(values, ":;"), "Loop", values),
           ("kernel :: cycles/s", "kernel", loop_source(values, "::"), "Loop", values)]
    for family, make, n in (("pipeline", rs_pipeline, 5), ("loops", rs_loops, 6),
                            ("alarm", rs_alarm, 6)):
        text, name = make(n)
        out.append((f"explore {family} N={n}, states/s", "explore", text, name, 0))
    return out


def measure(src: Path, kind: str, text: str, name: str, n: int) -> dict[str, float]:
    env = dict(os.environ, PYTHONPATH=str(src))
    done = subprocess.run([sys.executable, "-c", CHILD, kind, text, name, str(n)],
                          env=env, capture_output=True, text=True, timeout=1800, check=True)
    result: dict[str, float] = json.loads(done.stdout.strip().splitlines()[-1])
    return result


def main(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("before", type=Path)
    ap.add_argument("after", type=Path, nargs="?", default=HERE / "src")
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--values", type=int, default=5_000)
    args = ap.parse_args(argv)
    rows = []
    for label, kind, text, name, n in cases(args.values):
        got: dict[str, list[float]] = {"before": [], "after": []}
        extra = ""
        for r in range(args.rounds):
            order = ("before", "after") if r % 2 == 0 else ("after", "before")
            for which in order:
                fig = measure(getattr(args, which), kind, text, name, n)
                got[which].append(fig["rate"])
                if "states" in fig:
                    extra = f" ({int(fig['states'])} states)"
        b, a = statistics.median(got["before"]), statistics.median(got["after"])
        rows.append((label + extra, b, a, a / b))
        print(f"{label + extra:52} before {b:12,.0f}  after {a:12,.0f}  ratio {a / b:5.2f}",
              flush=True)
    worst = min(r[3] for r in rows)
    print(f"worst ratio {worst:.2f} (the target: no figure falls by more than 10 %)")
    return 0 if worst >= 0.9 else 1


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
