"""Benchmark of ``rs verify`` against SPIN: product states per second, on the families
of ``bench/bench_explore.py``, for a response property and a safety property.

For every family and size, both tools check the same LTL property of the same plan:
we in a fresh subprocess (:func:`child`: parse and compile, then the check alone is
timed, CPU seconds), SPIN with the labelled Promela twin of ``bench/_promela_ltl.py``
(``spin -a`` with the property as an ``ltl`` block, ``gcc -O2 -DNOREDUCE``, ``pan -a``:
acceptance cycles, no partial-order reduction), in the same run.  The figures:

* **states**: product states visited (ours: the states of the product of the plan's
  LTS with the automaton of the negation that the search reached; SPIN: pan's
  "states, stored", which counts the system state with the never claim's);
* **states/s**: states per CPU second of the search (ours) and of ``pan`` (SPIN);
* **ratio**: ours / SPIN's; the target is at least 0.1, for the median over the checks
  with at least 10,000 product states (below that pan's start-up is most of its time);
* **time**: our seconds / SPIN's, for the same verdict (SPIN's product has more states:
  ``last`` splits every state by the label that led to it, and the never claim takes a
  step of its own);
* **B/state**: our peak RSS minus that of a child that stops just before the check,
  per product state (it covers the states of the plan too, which the check explores).

The properties (all hold, so both tools search the whole product):

=========  ===========================================  ===========================
family     response                                     safety
=========  ===========================================  ===========================
pipeline   ``always (x0?1 -> eventually xN!1)``         ``always any`` (never ends)
loops      ``always (a0?_ -> eventually tau)``          ``always any``
alarm      ``always (button?_ -> eventually not any)``  ``any unless button?_``
=========  ===========================================  ===========================

Run with ``python -m bench --only verify`` or ``python bench/bench_verify.py``
(``--quick``, ``--families``, ``--sizes``, ``--no-spin``, ``--repeat``).
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import tempfile
import time
from pathlib import Path

if __package__ in (None, ""):  # run as a script: make `bench` importable
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from bench._promela_ltl import MODELS, check_with_spin
from bench.bench_explore import FAMILIES, print_setup, run_measured

TARGET_RATIO = 0.1
#: checks with at least this many product states (ours) count for the verdict: below
#: it pan's start-up, not its search, is most of its time
COUNTED_MIN_STATES = 10_000
SIZES = {"pipeline": (2, 3), "loops": (2, 3), "alarm": (4, 6)}
QUICK = {"pipeline": (3,), "loops": (3,), "alarm": (5,)}


def properties(family: str, n: int) -> dict[str, str]:
    """The response and the safety property of ``family`` at size ``n``."""
    if family == "pipeline":
        return {"response": f"always (x0?1 -> eventually x{n}!1)", "safety": "always any"}
    if family == "loops":
        return {"response": "always (a0?_ -> eventually tau)", "safety": "always any"}
    return {"response": "always (button?_ -> eventually not any)",
            "safety": "any unless button?_"}


def plan_text(family: str, n: int) -> str:
    text, term = FAMILIES[family].rs(n)
    return text + f"Plan = {term}\n"


def child(family: str, n: int, kind: str, check: bool) -> int:
    """Check one property in this (fresh) process; print the figures as one JSON line."""
    from robotschemas.loader import parse_text, resolve_target
    from robotschemas.semantics.compile import Compiler
    from robotschemas.semantics.explore import successors
    from robotschemas.verify.check import Property, check_ltl
    from robotschemas.verify.parse import parse_ltl
    from robotschemas.verify.space import on_the_fly

    formula = properties(family, n)[kind]
    model, term = resolve_target(parse_text(plan_text(family, n)), "Plan", None)
    compiler = Compiler(model)
    node = compiler.term(term)
    f = parse_ltl(formula)
    space = on_the_fly(successors(node, model, timed=FAMILIES[family].timed, max_live=None,
                                  compiler=compiler), 50_000_000)
    if not check:
        print(json.dumps({"baseline": True}))
        return 0
    c0 = time.process_time()
    w0 = time.perf_counter()
    v = check_ltl(space, Property(formula, "Plan", formula), f, model.domain,
                  dict(model.enum_constants))
    print(json.dumps({"holds": v.holds, "states": v.states, "lts_states": space.size,
                      "cpu": time.process_time() - c0, "wall": time.perf_counter() - w0,
                      "method": v.method}))
    return 0


def run_ours(family: str, n: int, kind: str, repeat: int) -> dict[str, float]:
    script = str(Path(__file__).resolve())
    runs = []
    for _ in range(repeat):
        ran = run_measured([sys.executable, script, "--child", family, str(n), kind])
        if ran.code != 0:
            raise RuntimeError(f"child failed for {family} N={n} {kind}:\n{ran.err.strip()}")
        fig = json.loads(ran.out.strip().splitlines()[-1])
        fig["peak_mb"] = ran.maxrss_mb if ran.maxrss_mb is not None else float("nan")
        runs.append(fig)
        if fig["cpu"] > 20:  # long enough: one run says it
            break
    base = run_measured([sys.executable, script, "--child", family, str(n), kind,
                         "--baseline"])
    out = dict(runs[0])
    out["cpu"] = statistics.median(r["cpu"] for r in runs)
    out["peak_mb"] = statistics.median(r["peak_mb"] for r in runs)
    out["base_mb"] = base.maxrss_mb if base.maxrss_mb is not None else float("nan")
    out["runs"] = len(runs)
    return out


def run_spin(family: str, n: int, kind: str, workdir: Path, expected: int,
             repeat: int) -> dict[str, float]:
    model = MODELS[family](n)
    formula = properties(family, n)[kind]
    runs = [check_with_spin(model, formula, workdir, expected) for _ in range(repeat)]
    out = dict(runs[0])
    out["cpu"] = statistics.median(r["cpu"] for r in runs)
    return out


HEAD = ("N", "property", "holds", "states", "s", "states/s", "B/state", "SPIN holds",
        "SPIN states", "SPIN s", "SPIN MB", "SPIN states/s", "ratio", "time")


def _rate(states: float, cpu: float) -> float:
    return states / max(cpu, 1e-6)


def main(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(prog="python -m bench --only verify",
                                 description="rs verify vs SPIN: product states per second")
    ap.add_argument("--quick", action="store_true", help="small sizes only")
    ap.add_argument("--families", default=",".join(SIZES))
    ap.add_argument("--sizes", default="", help="comma-separated N (for every family)")
    ap.add_argument("--repeat", type=int, default=3, help="runs per case (median)")
    ap.add_argument("--no-spin", action="store_true")
    ap.add_argument("--target", type=float, default=TARGET_RATIO)
    ap.add_argument("--child", nargs=3, metavar=("FAMILY", "N", "KIND"),
                    help=argparse.SUPPRESS)
    ap.add_argument("--baseline", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.child:
        return child(args.child[0], int(args.child[1]), args.child[2], not args.baseline)
    names = [f.strip() for f in args.families.split(",") if f.strip()]
    unknown = [f for f in names if f not in SIZES]
    if unknown:
        print(f"bench_verify: unknown family {', '.join(unknown)}", file=sys.stderr)
        return 2
    began = time.perf_counter()
    print("verify benchmark: rs verify vs SPIN (pan -a, no partial-order reduction)"
          + (" (--quick)" if args.quick else ""))
    use_spin = print_setup(args.no_spin, "gcc -O2 -DNOREDUCE; pan -a")
    print("  states: product states visited (SPIN: 'states, stored'); s: CPU seconds of "
          "the search (ours) or of pan; B/state: our peak RSS above a child that stops "
          f"before the check, per product state; median of {args.repeat} runs")
    ratios: list[float] = []
    code = 0
    with tempfile.TemporaryDirectory(prefix="rs-bench-verify-") as tmp:
        for name in names:
            sizes = tuple(int(x) for x in args.sizes.split(",") if x.strip()) \
                if args.sizes else (QUICK if args.quick else SIZES)[name]
            rows: list[tuple[str, ...]] = [HEAD]
            for n in sizes:
                for kind in ("response", "safety"):
                    try:
                        ours = run_ours(name, n, kind, args.repeat)
                    except RuntimeError as e:
                        print(f"  error: {e}")
                        code = 1
                        continue
                    rate = _rate(ours["states"], ours["cpu"])
                    per = (ours["peak_mb"] - ours["base_mb"]) * 2**20 / max(ours["states"], 1)
                    cells = [str(n), kind, str(ours["holds"]), f"{ours['states']:,}",
                             f"{ours['cpu']:.3f}", f"{rate:,.0f}", f"{max(per, 0):,.0f}"]
                    if use_spin:
                        try:
                            sp = run_spin(name, n, kind, Path(tmp) / f"{name}_{n}_{kind}",
                                          int(ours["states"]) * 8, args.repeat)
                        except (OSError, RuntimeError) as e:
                            print(f"  note: SPIN failed on {name} N={n} {kind}: {e}")
                            sp = None
                        if sp is not None:
                            srate = _rate(sp["states"], sp["cpu"])
                            ratio = rate / srate
                            if ours["states"] >= COUNTED_MIN_STATES:
                                ratios.append(ratio)
                            if bool(sp["holds"]) != ours["holds"]:
                                print(f"  VERDICTS DIFFER: {name} N={n} {kind}")
                                code = 1
                            cells += [str(bool(sp["holds"])), f"{int(sp['states']):,}",
                                      f"{sp['cpu']:.3f}", f"{sp['peak_mb']:.0f}",
                                      f"{srate:,.0f}", f"{ratio:.2f}",
                                      f"{ours['cpu'] / max(sp['cpu'], 1e-6):.2f}"]
                    rows.append(tuple(cells) + ("",) * (len(HEAD) - len(cells)))
            print(f"\n{name}: {FAMILIES[name].title}")
            widths = [max(len(r[i]) for r in rows) for i in range(len(HEAD))]
            for i, r in enumerate(rows):
                print("  " + "  ".join(c.rjust(w) for c, w in zip(r, widths, strict=True)))
                if i == 0:
                    print("  " + "  ".join("-" * w for w in widths))
    print()
    if ratios:
        med = statistics.median(ratios)
        verdict = "PASS" if med >= args.target else "MISS"
        print(f"{verdict}: median ratio of product states/s, ours / SPIN's, {med:.2f} over "
              f"the {len(ratios)} checks with >= {COUNTED_MIN_STATES:,} product states "
              f"(target {args.target}); lowest {min(ratios):.2f}")
        if verdict == "MISS":
            code = max(code, 1)
    else:
        print(f"no check with SPIN's figures reached {COUNTED_MIN_STATES:,} product states: "
              "no verdict")
    print(f"benchmark time {time.perf_counter() - began:.0f} s")
    return code


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
