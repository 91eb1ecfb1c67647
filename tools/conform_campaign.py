"""Run random plans in the kernel and check every run against the analyser.

Usage: ``python tools/conform_campaign.py SEED COUNT [--depth D] [--max-states N]``.
The plans are those of :mod:`robotschemas.kernel.campaign` (every primitive and
operator, random scripted inputs, runs until time 6).  Prints every plan that does not
conform (at most 20) and a final line ``bad B of N (U undecided)``; exits 1 if B > 0.
docs/kernel.md reports the campaigns run with it.
"""

from __future__ import annotations

import argparse
import sys
import time

from robotschemas.kernel.campaign import campaign


def main(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("seed", type=int)
    ap.add_argument("count", type=int)
    ap.add_argument("--depth", type=int, default=4)
    ap.add_argument("--max-states", type=int, default=5000)
    args = ap.parse_args(argv)
    bad = checked = undecided = 0
    began = time.perf_counter()
    for v in campaign(args.seed, args.count, args.depth, args.max_states):
        if v.conforms is None:
            undecided += 1
            continue
        checked += 1
        if v.conforms is False:
            bad += 1
            if bad <= 20:
                inputs = " ".join(v.inputs)
                print(f"{v.plan}  (seed {v.seed}{', ' + inputs if inputs else ''}): "
                      f"{v.status}; {v.message}", flush=True)
    print(f"bad {bad} of {checked} ({undecided} undecided) in "
          f"{time.perf_counter() - began:.0f} s")
    return 1 if bad else 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
