"""``rs minimize`` as a whole process, and the ``.aut`` reader (for bench_minimize).

* the issue's 180,000-transition file: 60,000 states with 3 random transitions each
  over ``a, b, c, tau`` (not restricted to the reachable part, as a file may be);
  ``rs minimize F.aut`` (reachable part, the default) and ``--no-reach`` (all of it,
  the work bispy does) run as processes, start to exit, median of ``repeat`` runs,
  against bispy's Paige–Tarjan alone on the whole LTS (a worker of bench_minimize);
* the 2-million-transition file (the random generator at 710,000 states): reading it
  with ``read_aut`` against the line-by-line reader it replaced (kept as the
  reference), and ``rs minimize --equiv branching`` on it with its peak RSS per
  million transitions.
"""

from __future__ import annotations

import json
import resource
import statistics
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["MCRL2_PROCESS", "file_2m", "file_180k", "file_generated", "process", "read_figures",
           "worker"]

WORKER = "--process-worker"


def file_180k(folder: Path) -> Path:
    """The 60,000-state, 180,000-transition file (seeded)."""
    from robotschemas.equivalence import write_aut
    from robotschemas.semantics.lts import LTS

    path = folder / "random-180k.aut"
    if not path.exists():
        n = 60_000
        rng = np.random.default_rng(7)
        src = np.repeat(np.arange(n, dtype=np.int64), 3)
        lab = rng.integers(0, 4, size=src.shape[0], dtype=np.int64)
        dst = rng.integers(0, n, size=src.shape[0], dtype=np.int64)
        write_aut(LTS(("a", "b", "c", "tau"), 0, np.zeros(n, dtype=np.int8), src, lab, dst),
                  path)
    return path


def file_2m(folder: Path, n: int = 710_000) -> Path:
    """The random LTS of ``n`` states (about 2 M transitions at the default) as .aut."""
    try:
        from bench._lts_gen import random_lts
    except ImportError:
        from _lts_gen import random_lts  # type: ignore[no-redef]
    from robotschemas.equivalence import write_aut

    path = folder / f"random-{n}.aut"
    if not path.exists():
        write_aut(random_lts(n, 2024), path)
    return path


#: mCRL2's ltsconvert on this machine, whole process, medians of 3 (the issue's figures;
#: mCRL2 cannot be installed here): (equivalence, kind, states) -> seconds
MCRL2_PROCESS = {
    ("strong", "random", 100_000): 0.85,
    ("strong", "blown-up", 100_000): 0.35,
    ("strong", "random", 1_000_000): 10.9,
    ("strong", "blown-up", 1_000_000): 5.8,
    ("branching", "random", 100_000): 1.3,
    ("branching", "random", 1_000_000): 12.5,
}


def file_generated(folder: Path, kind: str, n: int) -> Path:
    """The benchmark's seeded random or blown-up LTS of about ``n`` states, as .aut."""
    try:
        from bench._lts_gen import blown_up_lts, random_lts
    except ImportError:
        from _lts_gen import blown_up_lts, random_lts  # type: ignore[no-redef]
    from robotschemas.equivalence import write_aut

    path = folder / f"{kind}-{n}.aut"
    if not path.exists():
        lts = random_lts(n, 2024) if kind == "random" else blown_up_lts(n, 2025)[0]
        write_aut(lts, path)
    return path


def worker(argv: list[str]) -> dict[str, Any]:
    """Run in a fresh process: ``read`` or ``lines`` PATH, or ``rs`` ARGS...; report."""
    start = time.perf_counter()
    if argv[0] == "read":
        from robotschemas.equivalence import read_aut

        lts = read_aut(argv[1])
        out: dict[str, Any] = {"transitions": lts.num_transitions}
    elif argv[0] == "lines":
        from robotschemas.equivalence._aut_lines import read_aut_lines

        with open(argv[1], encoding="utf-8") as fh:
            lts = read_aut_lines(fh)
        out = {"transitions": lts.num_transitions}
    else:
        import contextlib
        import io

        from robotschemas.cli.main import main

        with contextlib.redirect_stdout(io.StringIO()):
            out = {"code": main(argv[1:])}
    out["seconds"] = time.perf_counter() - start
    out["peak_mb"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    return out


def _spawn(argv: list[str], timeout: float) -> dict[str, Any] | None:
    script = str(Path(__file__).resolve().parent / "bench_minimize.py")
    try:
        done = subprocess.run([sys.executable, script, WORKER, json.dumps(argv)],
                              capture_output=True, text=True, timeout=timeout, check=False)
    except subprocess.TimeoutExpired:
        return None
    if done.returncode != 0:
        print(f"  worker failed ({' '.join(argv)}):\n{done.stderr[-2000:]}", flush=True)
        return None
    result: dict[str, Any] = json.loads(done.stdout.strip().splitlines()[-1])
    return result


def process(args: list[str], repeat: int, timeout: float = 600) -> dict[str, Any] | None:
    """``rs ARGS`` as a whole process (interpreter start to exit), median of ``repeat``:
    wall time (``seconds``) and CPU time (``cpu``: user + system of the process)."""
    walls, cpus = [], []
    for _ in range(repeat):
        start = time.perf_counter()
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        try:
            done = subprocess.run([sys.executable, "-m", "robotschemas.cli.main", *args],
                                  capture_output=True, text=True, timeout=timeout,
                                  check=False)
        except subprocess.TimeoutExpired:
            return None
        walls.append(time.perf_counter() - start)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpus.append(after.ru_utime + after.ru_stime - before.ru_utime - before.ru_stime)
        if done.returncode != 0:
            print(f"  rs {' '.join(args)} failed:\n{done.stderr[-2000:]}", flush=True)
            return None
    inside = _spawn(["rs", *args], timeout)
    return {"seconds": statistics.median(walls), "cpu": statistics.median(cpus),
            "runs": len(walls),
            "peak_mb": inside["peak_mb"] if inside else float("nan"),
            "output": json.loads(done.stdout) if args[-1] == "--json" else done.stdout}


def read_figures(path: Path, repeat: int) -> tuple[dict[str, Any] | None, dict[str, Any] | None]:
    """``read_aut`` (median of ``repeat`` processes) and the line reader (one run)."""
    runs = [r for r in (_spawn(["read", str(path)], 600) for _ in range(repeat)) if r]
    fast = None
    if runs:
        fast = dict(runs[0])
        fast["seconds"] = statistics.median(r["seconds"] for r in runs)
        fast["peak_mb"] = max(r["peak_mb"] for r in runs)
    return fast, _spawn(["lines", str(path)], 1200)
