"""Benchmark of strong (and branching) minimisation against the bispy peer.

Inputs (seeded, see ``bench/_lts_gen.py``), at 10^4, 10^5 and 10^6 states:

* ``random``: 3 transitions per state over ``a, b, c, tau`` with random targets,
  restricted to the part reachable from state 0 (actual sizes are printed);
* ``blown-up``: a random LTS of n/10 states with every state copied ten times and
  every transition sent to a random copy of its target; its number of blocks must
  equal that of the small LTS, which is checked.

Measured, each run in a fresh worker subprocess: ``minimize(lts)`` with the default
method (``paige-tarjan``, the C Paige–Tarjan of the native core, O(m log n); without the
core ``hopcroft``), with ``method="signature"`` (numpy signature refinement) and with
``method="hopcroft"`` (batched Paige–Tarjan over numpy, O(m log n) gathered work), and
bispy's Paige–Tarjan (PyPI ``bispy``, the ``bench`` extra that ``make bench`` installs)
on the standard encoding of the LTS as an unlabelled graph: one extra node per
transition, initial partition separating states by status and transition nodes by
label; only blocks of original states are counted. Times are the median of ``--repeat``
runs (default 3) up to 10^5 states and one run at 10^6; bispy runs ``--repeat`` times at
10^4, once at 10^5 (about 1.5 minutes each) and not above ``--bispy-max`` states
(default 10^5). Only the algorithm call is timed (not building the LTS or bispy's
networkx graph). Memory is the peak RSS of the worker process (its
``getrusage(RUSAGE_SELF).ru_maxrss`` at exit: interpreter, numpy, the generated LTS and
the algorithm) and, in brackets, the growth of that peak during the timed call. The
targets are checked for the default method and for ``signature``. Branching
minimisation is timed at 10^4 and 10^5 (no target), with the default method
(``hybrid``: signature rounds handed over to Groote–Wijs) and with ``groote-wijs``
(O(m (log n + log |Act|)), native when the core is built; one run at 10^5).

Run: ``python bench/bench_minimize.py`` or ``python -m bench --only minimize``
(``--sizes 1e4,1e5``, ``--repeat``, ``--bispy-max``, ``--quick``).  Exit code 0 when
every target and check passes, 1 otherwise.
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import resource
import statistics
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

try:
    from bench import _minimize_process as _mp
except ImportError:
    import _minimize_process as _mp  # type: ignore[no-redef]

TARGET_RANDOM_1E6 = 16.0
TARGET_BLOWN_1E6 = 7.0
TARGET_SPEEDUP = 20.0
#: rs minimize of the 180k-transition file, as a whole process, against bispy alone
TARGET_PROCESS_SPEEDUP = 20.0
#: the vectorised .aut reader against the line reader it replaced
TARGET_READ_SPEEDUP = 10.0
#: peak RSS of rs minimize --equiv branching, MB per million transitions
TARGET_BRANCHING_MB_PER_M = 1024.0
SEEDS = {"random": 2024, "blown-up": 2025}
MCRL2 = (
    ("random", 100_000, 0.39, "282 k transitions"),
    ("random", 1_000_000, 5.5, "2.8 M transitions"),
    ("blown-up", 1_000_000, 2.4, ""),
)


def _make(kind: str, n: int, path: str = "") -> tuple[Any, int]:
    try:
        from bench._lts_gen import blown_up_lts, random_lts
    except ImportError:
        from _lts_gen import blown_up_lts, random_lts  # type: ignore[no-redef]
    from robotschemas.equivalence import partition, read_aut

    if kind == "aut":
        return read_aut(path), -1
    if kind == "random":
        return random_lts(n, SEEDS[kind]), -1
    big, small = blown_up_lts(n, SEEDS[kind])
    return big, int(partition(small).max()) + 1


def _worker(spec: dict[str, Any]) -> dict[str, Any]:
    """One measured run (executed in a fresh subprocess)."""
    lts, expected = _make(spec["kind"], spec["n"], spec.get("path", ""))
    tool = spec["tool"]
    graph = partition0 = None
    if tool == "bispy":
        import networkx as nx

        n, m = lts.num_states, lts.num_transitions
        graph = nx.DiGraph()
        graph.add_nodes_from(range(n + m))
        graph.add_edges_from((s, n + i) for i, s in enumerate(lts.src.tolist()))
        graph.add_edges_from((n + i, t) for i, t in enumerate(lts.dst.tolist()))
        groups: dict[tuple[str, int], list[int]] = {}
        for s, st in enumerate(lts.status.tolist()):
            groups.setdefault(("state", st), []).append(s)
        for i, a in enumerate(lts.lab.tolist()):
            groups.setdefault(("label", a), []).append(n + i)
        partition0 = [tuple(v) for v in groups.values()]
    from robotschemas.equivalence import minimize

    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    start = time.perf_counter()
    if tool == "bispy":
        from bispy import compute_maximum_bisimulation

        result = compute_maximum_bisimulation(graph, partition0)
        blocks = sum(1 for b in result if b[0] < lts.num_states)
    else:
        eq, method = tool.split(":")
        small = minimize(lts, eq, method=None if method == "default" else method)
        blocks = small.num_states
    seconds = time.perf_counter() - start
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    return {
        "seconds": seconds,
        "blocks": blocks,
        "expected": expected,
        "states": lts.num_states,
        "transitions": lts.num_transitions,
        "peak_mb": peak / 1024,
        "grow_mb": (peak - before) / 1024,
    }


def _run(kind: str, n: int, tool: str, repeat: int, timeout: float,
         path: str = "") -> dict[str, Any] | None:
    """Median over ``repeat`` worker subprocesses; None on timeout or failure."""
    runs = []
    for _ in range(repeat):
        spec = json.dumps({"kind": kind, "n": n, "tool": tool, "path": path})
        try:
            done = subprocess.run(
                [sys.executable, str(Path(__file__).resolve()), "--worker", spec],
                capture_output=True,
                text=True,
                timeout=timeout,
                check=False,
            )
        except subprocess.TimeoutExpired:
            return None
        if done.returncode != 0:
            print(f"  worker failed ({tool}, {kind}, {n}):\n{done.stderr[-2000:]}", flush=True)
            return None
        runs.append(json.loads(done.stdout.strip().splitlines()[-1]))
    out = dict(runs[0])
    out["seconds"] = statistics.median(r["seconds"] for r in runs)
    out["peak_mb"] = max(r["peak_mb"] for r in runs)
    out["grow_mb"] = max(r["grow_mb"] for r in runs)
    out["runs"] = len(runs)
    return out


def _have_bispy() -> bool:
    """Whether the peer is installed (the ``bench`` extra: ``make bench`` installs it)."""
    return importlib.util.find_spec("bispy") is not None


def _fmt(r: dict[str, Any] | None) -> str:
    if r is None:
        return "-"
    return f"{r['seconds']:8.3f}s {r['peak_mb']:6.0f}MB(+{r['grow_mb']:.0f})"


def _process_section(args: argparse.Namespace, repeat: int,
                     bispy: bool) -> list[tuple[str, bool | None]]:
    """rs minimize as a whole process, and reading .aut; returns the targets."""
    import tempfile

    targets: list[tuple[str, bool | None]] = []
    with tempfile.TemporaryDirectory(prefix="bench-minimize-") as tmp:
        folder = Path(tmp)
        f180 = _mp.file_180k(folder)
        print(f"\nrs minimize as a whole process (start to exit), median of {repeat}, on "
              f"{f180.name} (60000 states, 180000 transitions):", flush=True)
        whole = _mp.process(["minimize", str(f180), "--json"], repeat)
        every = _mp.process(["minimize", str(f180), "--no-reach", "--json"], repeat)
        peer = _run("aut", 0, "bispy", 1, args.bispy_timeout, str(f180)) if bispy else None
        for name, r in (("rs minimize F.aut (reachable part)", whole),
                        ("rs minimize --no-reach F.aut (all states)", every),
                        ("bispy Paige-Tarjan alone, all states", peer)):
            if r is None:
                print(f"  {name:44} -")
                continue
            extra = ""
            if "output" in r:
                extra = f"{r['output']['states']} states -> {r['output']['blocks']} blocks"
            elif "blocks" in r:
                extra = f"{r['states']} states -> {r['blocks']} blocks"
            cpu = f" (CPU {r['cpu']:.3f} s)" if "cpu" in r else ""
            print(f"  {name:44} {r['seconds']:8.3f} s{cpu}  {r['peak_mb']:6.0f} MB  {extra}",
                  flush=True)
        if every is not None and peer is not None:
            speed = peer["seconds"] / every["seconds"]
            targets.append((f"rs minimize --no-reach (whole process) at least "
                            f"{TARGET_PROCESS_SPEEDUP:g}x bispy's Paige-Tarjan alone on "
                            f"180k transitions (measured {speed:.1f}x)",
                            speed >= TARGET_PROCESS_SPEEDUP))
            if whole is not None:
                print(f"  default (reachable part): {peer['seconds'] / whole['seconds']:.1f}x "
                      "bispy's time on all states")
        big = _mp.file_2m(folder, int(args.read_states))
        fast, lines = _mp.read_figures(big, repeat)
        print(f"\nreading {big.name} ({big.stat().st_size / 1e6:.0f} MB):", flush=True)
        for name, r in (("read_aut (vectorised)", fast), ("the line reader", lines)):
            if r is not None:
                print(f"  {name:44} {r['seconds']:8.3f} s  {r['peak_mb']:6.0f} MB  "
                      f"{r['transitions']} transitions", flush=True)
        if fast is not None and lines is not None:
            speed = lines["seconds"] / fast["seconds"]
            targets.append((f"read_aut at least {TARGET_READ_SPEEDUP:g}x the line reader on "
                            f"{fast['transitions']} transitions (measured {speed:.1f}x)",
                            speed >= TARGET_READ_SPEEDUP))
        br = _mp.process(["minimize", str(big), "--equiv", "branching", "--json"], 1)
        if br is not None:
            per = br["peak_mb"] / (br["output"]["transitions"] / 1e6)
            print(f"  rs minimize --equiv branching {br['seconds']:8.3f} s (CPU "
                  f"{br['cpu']:.3f} s), peak "
                  f"{br['peak_mb']:.0f} MB = {per:.0f} MB per million transitions", flush=True)
            targets.append((f"branching rs minimize within {TARGET_BRANCHING_MB_PER_M:g} MB "
                            f"per million transitions (measured {per:.0f} MB)",
                            per <= TARGET_BRANCHING_MB_PER_M))
        targets += _mcrl2_section(folder, args, repeat)
    return targets


def _mcrl2_section(folder: Path, args: argparse.Namespace,
                   repeat: int) -> list[tuple[str, bool | None]]:
    """rs minimize IN.aut --aut OUT.aut (as ltsconvert reads and writes) against mCRL2."""
    targets: list[tuple[str, bool | None]] = []
    sizes = [n for n in (100_000, 1_000_000) if n <= args.process_max]
    print(f"\nrs minimize IN.aut --aut OUT.aut as a whole process, median of {repeat}, "
          "beside mCRL2's ltsconvert (the issue's figures for this machine, not measured "
          "here):", flush=True)
    print("  wall time (CPU time of the process in brackets); the ratio is wall / mCRL2")
    print(f"  {'equivalence':>11} {'kind':>9} {'states':>8} {'trans':>8} {'blocks':>8} "
          f"{'default':>17} {'O(m log n)':>17} {'mCRL2':>7}  ratio (ours / mCRL2)")
    for (eq, kind, n), theirs in _mp.MCRL2_PROCESS.items():
        if n not in sizes:
            continue
        path = _mp.file_generated(folder, kind, n)
        out = str(folder / "out.aut")
        base = ["minimize", str(path), "--equiv", eq, "--aut", out, "--json"]
        ours = _mp.process(base, repeat)
        good = "paige-tarjan" if eq == "strong" else "groote-wijs"
        bound = None
        if eq == "strong" or n <= args.gw_max:
            bound = _mp.process([*base[:-1], "--method", good, "--json"],
                                repeat if n <= 100_000 else 1)
        if ours is None:
            print(f"  {eq:>11} {kind:>9} {n:>8}  failed")
            continue
        o = ours["output"]
        cell = f"{bound['seconds']:7.2f}s ({bound['cpu']:6.2f})" if bound else f"{'-':>17}"
        mine = f"{ours['seconds']:7.2f}s ({ours['cpu']:6.2f})"
        print(f"  {eq:>11} {kind:>9} {o['states']:>8} {o['transitions']:>8} "
              f"{o['blocks']:>8} {mine:>17} {cell:>17} {theirs:6.2f}s  "
              f"{ours['seconds'] / theirs:.2f}" + (
                  f" (O(m log n): {bound['seconds'] / theirs:.2f})" if bound else ""),
              flush=True)
        targets.append((f"{eq} {kind} {n}: rs minimize at or ahead of mCRL2's "
                        f"{theirs:g} s (measured {ours['seconds']:.2f} s, CPU "
                        f"{ours['cpu']:.2f} s)", ours["seconds"] <= theirs))
        if bound is not None:
            targets.append((f"{eq} {kind} {n}: {good} at or ahead of mCRL2's {theirs:g} s "
                            f"(measured {bound['seconds']:.2f} s, CPU {bound['cpu']:.2f} s)",
                            bound["seconds"] <= theirs))
    return targets


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="bench_minimize", description=__doc__.split("\n")[0])
    ap.add_argument("--sizes", default="1e4,1e5,1e6", help="comma-separated state counts")
    ap.add_argument("--repeat", type=int, default=3, help="runs per figure up to 1e5 states")
    ap.add_argument("--bispy-max", type=float, default=1e5, help="largest size bispy runs on")
    ap.add_argument("--bispy-timeout", type=float, default=400.0, help="seconds per bispy run")
    ap.add_argument("--no-pt", action="store_true", help="skip the hopcroft runs")
    ap.add_argument("--no-hopcroft", action="store_true",
                    help="skip the runs of the other numpy method (signature)")
    ap.add_argument("--quick", action="store_true", help="sizes 1e4 only, one run each")
    ap.add_argument("--process-only", action="store_true",
                    help="only the whole-process figures (rs minimize, reading .aut)")
    ap.add_argument("--no-process", action="store_true", help="skip the whole-process figures")
    ap.add_argument("--read-states", type=float, default=710_000,
                    help="states of the random LTS whose .aut file is read (710000: 2 M "
                    "transitions)")
    ap.add_argument("--process-max", type=float, default=1e6,
                    help="largest LTS of the comparison with mCRL2's figures")
    ap.add_argument("--gw-max", type=float, default=1e6,
                    help="largest LTS that groote-wijs runs on as a whole process")
    ap.add_argument("--worker", help=argparse.SUPPRESS)
    ap.add_argument(_mp.WORKER, dest="process_worker", help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.worker:
        print(json.dumps(_worker(json.loads(args.worker))))
        return 0
    if args.process_worker:
        print(json.dumps(_mp.worker(json.loads(args.process_worker))))
        return 0
    sizes = [10_000] if args.quick else [int(float(x)) for x in args.sizes.split(",")]
    repeat = 1 if args.quick else args.repeat
    bispy = _have_bispy()
    if not bispy:
        print("note: bispy is not installed (pip install -e '.[bench]', as make bench does); "
              "the peer comparison is skipped", flush=True)
    process_targets: list[tuple[str, bool | None]] = []
    if not args.no_process:
        process_targets = _process_section(args, repeat, bispy)
    if args.process_only:
        return _verdict(process_targets, [])
    print(
        "strong minimisation, seconds (median) and peak RSS of the worker process "
        "(+ growth during the call)",
        flush=True,
    )
    head = (
        f"{'size':>8} {'kind':>9} {'states':>8} {'trans':>8} {'blocks':>7}  "
        f"{'default':>22}  {'signature':>22}  {'hopcroft':>22}  "
        f"{'bispy':>22}  {'bispy/ours':>10}"
    )
    print(head)
    Row = dict[str, Any] | None
    rows: list[tuple[int, str, dict[str, Any], Row, Row, Row]] = []
    checks: list[tuple[str, bool]] = []
    for n in sizes:
        reps = repeat if n <= 100_000 else 1
        for kind in ("random", "blown-up"):
            ours = _run(kind, n, "strong:default", reps, 3600)
            if ours is None:
                print(f"{n:>8} {kind:>9}  default method failed")
                checks.append((f"default method runs on {kind} {n}", False))
                continue
            hop = None if args.no_hopcroft else _run(kind, n, "strong:signature", reps, 3600)
            pt = None if args.no_pt else _run(kind, n, "strong:hopcroft", reps, 3600)
            peer = None
            if bispy and n <= args.bispy_max:
                peer = _run(kind, n, "bispy", reps if n <= 10_000 else 1, args.bispy_timeout)
            ratio = f"{peer['seconds'] / ours['seconds']:9.1f}x" if peer else "skipped"
            print(
                f"{n:>8} {kind:>9} {ours['states']:>8} {ours['transitions']:>8} "
                f"{ours['blocks']:>7}  {_fmt(ours):>22}  {_fmt(hop):>22}  {_fmt(pt):>22}  "
                f"{_fmt(peer):>22}  {ratio:>10}",
                flush=True,
            )
            rows.append((n, kind, ours, hop, pt, peer))
            if hop is not None:
                checks.append(
                    (
                        f"signature finds the same blocks ({kind} {n})",
                        hop["blocks"] == ours["blocks"],
                    )
                )
            if pt is not None:
                checks.append(
                    (
                        f"hopcroft finds the same blocks ({kind} {n})",
                        pt["blocks"] == ours["blocks"],
                    )
                )
            if peer is not None:
                checks.append(
                    (f"bispy finds the same blocks ({kind} {n})", peer["blocks"] == ours["blocks"])
                )
            if kind == "blown-up":
                checks.append(
                    (
                        f"blown-up {n}: blocks = blocks of the small LTS ({ours['expected']})",
                        ours["blocks"] == ours["expected"],
                    )
                )
    if bispy and any(n > args.bispy_max for n in sizes):
        print(
            f"(bispy skipped above {int(args.bispy_max)} states: about 85 s per run at 1e5, "
            "its pure-Python Paige-Tarjan would take far too long at 1e6)"
        )
    print(
        "\nmCRL2 ltsconvert -ebisim, reference figures for this machine class "
        "(given, not measured here):"
    )
    for kind, n, secs, note in MCRL2:
        mine = next((r[2]["seconds"] for r in rows if r[0] == n and r[1] == kind), None)
        ours_txt = f"ours {mine:.2f} s = {mine / secs:.2f}x mCRL2's time" if mine else ""
        print(f"  {kind:>9} {n:>8}: {secs:5.2f} s {note:18} {ours_txt}")
    print("\nbranching minimisation, no target")
    print(f"{'size':>8} {'kind':>9} {'states':>8} {'trans':>8} {'blocks':>7}  "
          f"{'default (hybrid)':>22}  {'groote-wijs':>22}")
    for n in [s for s in sizes if s <= 100_000]:
        for kind in ("random", "blown-up"):
            r = _run(kind, n, "branching:default", repeat, 3600)
            gw = _run(kind, n, "branching:groote-wijs", repeat if n <= 10_000 else 1, 3600)
            if r:
                print(
                    f"{n:>8} {kind:>9} {r['states']:>8} {r['transitions']:>8} "
                    f"{r['blocks']:>7}  {_fmt(r):>22}  {_fmt(gw):>22}",
                    flush=True,
                )
                if gw is not None:
                    checks.append(
                        (
                            f"groote-wijs finds the same blocks ({kind} {n})",
                            gw["blocks"] == r["blocks"],
                        )
                    )
    targets: list[tuple[str, bool | None]] = []
    by = {(r[0], r[1]): r for r in rows}
    if 1_000_000 in sizes:
        for kind, limit in (("random", TARGET_RANDOM_1E6), ("blown-up", TARGET_BLOWN_1E6)):
            r = by.get((1_000_000, kind))
            for name, col in (("default", 2), ("signature", 3)):
                got = r[col] if r is not None else None
                if name == "signature" and args.no_hopcroft:
                    continue
                targets.append(
                    (
                        f"{kind} 1e6 in at most {limit:g} s, {name}"
                        + (f" (measured {got['seconds']:.2f} s)" if got else ""),
                        None if got is None else got["seconds"] <= limit,
                    )
                )
    for (n, kind), (_, _, ours, hop, _, peer) in sorted(by.items()):
        if peer is None:
            continue
        for name, got in (("default", ours), ("signature", hop)):
            if got is None:
                continue
            speedup = peer["seconds"] / got["seconds"]
            targets.append(
                (
                    f"at least {TARGET_SPEEDUP:g}x faster than bispy on {kind} {n}, {name} "
                    f"(measured {speedup:.0f}x)",
                    speedup >= TARGET_SPEEDUP,
                )
            )
    return _verdict(process_targets + targets, checks)


def _verdict(targets: list[tuple[str, bool | None]], checks: list[tuple[str, bool]]) -> int:
    print("\ntargets and checks")
    ok = True
    for text, passed in targets:
        word = "n/a " if passed is None else ("PASS" if passed else "MISS")
        ok = ok and bool(passed)
        print(f"  {word}  {text}")
    for text, passed in checks:
        ok = ok and passed
        print(f"  {'PASS' if passed else 'FAIL'}  {text}")
    return 0 if ok else 1


if __name__ == "__main__":
    raise SystemExit(main())
