"""Run the benchmarks: every ``bench/bench_*.py`` module's ``main(argv) -> int`` in turn.

``python -m bench`` runs them all; ``python -m bench --only parser`` (or
``--only parser,explore``) runs the named ones; arguments after ``--`` go to each
module's ``main``.  The exit code is the largest of the modules' codes (0: all passed).
"""

from __future__ import annotations

import argparse
import importlib
import pkgutil
import sys
from pathlib import Path


def available() -> list[str]:
    """Names of the benchmark modules (``bench_parser.py`` is ``parser``), sorted."""
    here = Path(__file__).resolve().parent
    return sorted(m.name.removeprefix("bench_") for m in pkgutil.iter_modules([str(here)])
                  if m.name.startswith("bench_"))


def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    rest: list[str] = []
    if "--" in argv:
        cut = argv.index("--")
        argv, rest = argv[:cut], argv[cut + 1:]
    ap = argparse.ArgumentParser(prog="python -m bench", description=__doc__.split("\n")[0])
    ap.add_argument("--only", default="", help="comma-separated benchmark names")
    ap.add_argument("--list", action="store_true", help="list the benchmarks and stop")
    args = ap.parse_args(argv)
    names = available()
    if args.list:
        print("\n".join(names))
        return 0
    chosen = [n.strip() for n in args.only.split(",") if n.strip()] or names
    unknown = [n for n in chosen if n not in names]
    if unknown:
        print(f"python -m bench: no benchmark named {', '.join(unknown)} "
              f"(have: {', '.join(names)})", file=sys.stderr)
        return 2
    code = 0
    for name in chosen:
        module = importlib.import_module(f"{__package__ or 'bench'}.bench_{name}")
        print(f"== bench_{name}", flush=True)
        try:
            code = max(code, int(module.main(list(rest))))
        except SystemExit as e:  # e.g. an option this benchmark does not take
            print(f"bench_{name} stopped (exit {e.code}); going on with the others",
                  flush=True)
            code = max(code, e.code if isinstance(e.code, int) else 2)
    return code


if __name__ == "__main__":
    raise SystemExit(main())
