"""Benchmark of the front end: parse (and parse + check) a generated plan file.

The file has 10,000 definitions by default, varied the way real plans are: instances with
positional and named arguments, port lists, results and labels; every process operator;
networks and assemblages with ``connect`` and ``expose`` blocks; expressions; restrictions;
guarded recursion; own-line and trailing comments; blank lines; and statements that span
lines (an open bracket, a line ending with an operator, a line starting with ``connect``,
``expose`` or an operator).  The file is statically valid (``rs check`` is clean), so the
check timing covers the whole checker, not an early exit.

Figures: the median of ``--repeat`` runs (default 3) of ``parse_program`` and of
``parse_program`` + ``check_program``, as source lines per second (every line of the file,
comments and blank lines included, as a code editor counts them); the peak memory as the
tracemalloc peak of one parse (Python allocations only, measured in a separate untimed
run) and as ``ru_maxrss`` of a fresh subprocess that imports robotschemas and parses the
file once (the whole process: interpreter, lark, grammar tables, AST).

Beside it, *checking is linear*: files of chained definitions ``T1 = T0 ; A``,
``T2 = T1 ; A``, ... (each uses the one before, the case that was quadratic) of 1,000,
10,000 and 100,000 definitions are parsed and checked, and the CPU time per definition
at the largest size is compared with the smallest, for parse + check and for the check
alone; a linear front end keeps both ratios near 1 (the target: at most 2).

Run with ``python -m bench --only parser`` (``--defs``, ``--repeat``, ``--target``,
``--chain``).
"""

from __future__ import annotations

import argparse
import os
import random
import statistics
import subprocess
import sys
import tempfile
import time
import tracemalloc
from collections.abc import Callable

TARGET_LINES_PER_SECOND = 10_000
#: the chained files' sizes, and the largest ratio of per-definition check times allowed
CHAIN_SIZES = (1_000, 10_000, 100_000)
TARGET_CHAIN_RATIO = 2.0

HEADER = """\
// Generated benchmark plan for the RS front end (bench/bench_parser.py).
port p, q: 0..3, img, obj: {cup, box, "big ball"}, flag: bool

schema Move[x, y](p)(q) <r: 0..3>
schema Grip[f] <g>
schema Release
schema Sense[k]()(x)
schema Act[k](x)()
schema Wait <t>
schema Locate[m] <si>
schema Grasp[i]
schema Camera()(img)
schema Detect[th](img)(obj)
schema Track(obj)()
schema Select[phi, n] <x>
schema Jpos[i]()(x)
schema Jset(s, x)(u)
schema Jmot[i](u)()
schema Beep
"""


def _definition(i: int, rnd: random.Random) -> list[str]:
    """One definition (one to three lines) named after ``i``; refers only to earlier ones."""
    j = rnd.randrange(i) if i else 0
    k = rnd.randrange(1, 9)
    kind = i % 12
    if kind == 0 or i == 0:
        return [f"Pick{i}[a, b] = Move[a + {k}, y = b * 2]<r> : Grip[r] ; Release"]
    if kind == 1:
        return [f"Scan{i} = (Sense[{k}], Act[{k} + 1]) connect {{ Sense.x -> Act.x }}"]
    if kind == 2:
        return [f"Vision{i}[m] = [Camera, Detect[0.{k}], Track]",
                "    connect { Camera.img -> Detect.img, Detect.obj -> Track.obj }"]
    if kind == 3:
        return [f"Guard{i}[t] = Wait<t> : DELAY[t / 2] ## Pick{j - j % 12}[{k}, 2]"]
    if kind == 4:
        return [f'Loop{i} = Locate["cup"]<si> :: Grasp[si]  // one grasp per cup']
    if kind == 5:
        return [f"Sync{i}[n] = DELAY[n] :; (Release # INF)"]
    if kind == 6:
        return [f"Relay{i} = IN[p]<v> : OUT[q, (v + {k}) % 4]"]
    if kind == 7:
        return [f"Rec{i}[n] = Beep ; DELAY[max(n, 1)] ; Rec{i}[n - 1]"]
    if kind == 8:
        return [f'Sel{i}<x> == Select["phi", {k}]<x>']
    if kind == 9:
        return [f"Joint{i}[j](s)() = [Jpos[j]()(x), Jset(s, x)(u), Jmot[j](u)()]",
                "    connect { Jpos.x -> Jset.x, Jset.u -> Jmot.u }",
                "    expose { Jset.s as s }"]
    if kind == 10:
        return [f"Calc{i}[a, b] = Move[x = sqrt(a^2 + b^2), y = (a - b) % {k}]<r> :",
                "    Grip[r > 0 and not (a == b)] as g"]
    return [f"Plan{i} = (Pick{j - j % 12}[1, 2] # Wait<t>)",
            f"    ; DELAY[{k}] ; Release ## INF"]


def generate(n_defs: int = 10_000, seed: int = 0) -> str:
    """The benchmark file: :data:`HEADER` and ``n_defs`` definitions with comments."""
    rnd = random.Random(seed)
    out = [HEADER]
    for i in range(n_defs):
        if i % 25 == 0:
            out.append("")
            out.append(f"// ---- part {i // 25}: pick, scan, watch and repeat")
        out.extend(_definition(i, rnd))
    return "\n".join(out) + "\n"


def chained(n_defs: int) -> str:
    """``n_defs`` definitions, each using the one before: ``T1 = T0 ; A`` ..."""
    lines = ["port a, b", "schema A(a)(b)", "T0 = A"]
    lines.extend(f"T{i} = T{i - 1} ; A" for i in range(1, n_defs))
    return "\n".join(lines) + "\n"


def _chain_figures(sizes: tuple[int, ...], repeat: int) -> list[tuple[int, float, float]]:
    """(definitions, median CPU s of parse + check, median CPU s of check alone)."""
    from robotschemas.syntax.check import check_program
    from robotschemas.syntax.parser import parse_program

    out = []
    for n in sizes:
        text = chained(n)
        program = parse_program(text, "chain.rs")
        if not check_program(program).ok:
            raise SystemExit(f"bench_parser: the chained file of {n} definitions is not clean")
        both = _median_time(lambda t=text: check_program(parse_program(t, "chain.rs")),
                            repeat)[1]
        check = _median_time(lambda p=program: check_program(p), repeat)[1]
        out.append((n, both, check))
    return out


def _median_time(fn: Callable[[], object], repeat: int) -> tuple[float, float]:
    """Median wall time and median CPU time (process time) of ``repeat`` calls."""
    wall, cpu = [], []
    for _ in range(repeat):
        t0, c0 = time.perf_counter(), time.process_time()
        fn()
        wall.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)
    return statistics.median(wall), statistics.median(cpu)


_CHILD = """
import resource, sys
from robotschemas.syntax.parser import parse_program
text = open(sys.argv[1], encoding="utf-8").read()
parse_program(text, sys.argv[1])
print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)
"""


def _child_maxrss_kib(path: str) -> int | None:
    """``ru_maxrss`` (KiB on Linux) of a fresh process that parses ``path`` once."""
    try:
        res = subprocess.run([sys.executable, "-c", _CHILD, path], capture_output=True,
                             text=True, timeout=300, check=True)
        return int(res.stdout.strip().splitlines()[-1])
    except (OSError, subprocess.SubprocessError, ValueError, IndexError):
        return None


def main(argv: list[str]) -> int:
    from robotschemas.syntax.check import check_program
    from robotschemas.syntax.parser import _parser, parse_program

    ap = argparse.ArgumentParser(prog="python -m bench --only parser")
    ap.add_argument("--defs", type=int, default=10_000, help="definitions in the file")
    ap.add_argument("--repeat", type=int, default=3, help="runs per figure (median)")
    ap.add_argument("--target", type=float, default=TARGET_LINES_PER_SECOND,
                    help="lines per second that PASS")
    ap.add_argument("--chain", default=",".join(str(n) for n in CHAIN_SIZES),
                    help="sizes of the chained-definition files (comma-separated)")
    args = ap.parse_args(argv)

    text = generate(args.defs)
    lines = text.count("\n")
    t0 = time.perf_counter()
    _parser()  # grammar tables are built once per process; not part of the figures
    setup = time.perf_counter() - t0
    program = parse_program(text, "bench.rs")
    result = check_program(program)
    if not result.ok:
        first = result.errors[0]
        print(f"bench_parser: the generated file is not clean: {first.span}: {first.message}")
        return 1

    parse_s, parse_cpu = _median_time(lambda: parse_program(text, "bench.rs"), args.repeat)
    both_s, both_cpu = _median_time(lambda: check_program(parse_program(text, "bench.rs")),
                                    args.repeat)

    tracemalloc.start()
    parse_program(text, "bench.rs")
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    with tempfile.NamedTemporaryFile("w", suffix=".rs", delete=False, encoding="utf-8") as f:
        f.write(text)
    try:
        rss = _child_maxrss_kib(f.name)
    finally:
        os.unlink(f.name)

    rate, rate_both = lines / parse_s, lines / both_s
    cpu_rate, cpu_both = lines / parse_cpu, lines / both_cpu
    print(f"parser benchmark: {args.defs} definitions, {lines} lines, {len(text)} bytes; "
          f"median of {args.repeat}; load average {os.getloadavg()[0]:.2f}")
    print(f"  grammar setup       {setup * 1000:8.1f} ms (once per process)")
    print(f"  parse               {parse_s:8.3f} s wall {rate:10,.0f} lines/s   "
          f"{parse_cpu:6.3f} s CPU {cpu_rate:10,.0f} lines/s")
    print(f"  parse + check       {both_s:8.3f} s wall {rate_both:10,.0f} lines/s   "
          f"{both_cpu:6.3f} s CPU {cpu_both:10,.0f} lines/s")
    print(f"  peak memory         {peak / 2**20:8.1f} MiB tracemalloc peak of one parse")
    if rss is not None:
        print(f"                      {rss / 1024:8.1f} MiB ru_maxrss of a fresh process "
              "parsing the file")
    sizes = tuple(int(n) for n in args.chain.split(",") if n.strip())
    chain = _chain_figures(sizes, args.repeat)
    print(f"  chained definitions (Ti = Ti-1 ; A), median of {args.repeat}, CPU time:")
    for n, both, check in chain:
        print(f"    {n:>9,} definitions  parse + check {both:8.3f} s "
              f"{n / both:10,.0f} lines/s   check alone {check:8.3f} s "
              f"({check / n * 1e6:6.1f} us per definition)")
    small, large = chain[0], chain[-1]
    ratio = max((large[2] / large[0]) / (small[2] / small[0]),
                (large[1] / large[0]) / (small[1] / small[0]))
    # the verdict uses CPU time: on a shared machine other jobs stretch wall time (the
    # wall-time figure is printed too; on an idle machine the two agree)
    verdict = "PASS" if cpu_rate >= args.target else "MISS"
    linear = "PASS" if ratio <= TARGET_CHAIN_RATIO else "MISS"
    print(f"{linear}: parsing and checking are linear: the time per definition (parse + "
          f"check, and check alone; the larger ratio) at {large[0]:,} definitions is "
          f"{ratio:.2f}x that at {small[0]:,} (target at most {TARGET_CHAIN_RATIO:g}x)")
    print(f"{verdict}: parse {cpu_rate:,.0f} lines/s of CPU time, {rate:,.0f} lines/s of "
          f"wall time (target {args.target:,.0f} lines/s)")
    return 0
