"""Benchmark of the behaviour-tree front end: import and analysis of BehaviorTree.CPP
trees.

Two inputs: the largest tree of ``examples/bt`` (``patrol.xml`` ``Patrol``, the one
with the largest state space) and a generated tree of ``--nodes`` nodes (default 1,000):
Sequences, Fallbacks, Inverters, Retries, Repeats, Timeouts and an occasional
ReactiveSequence over abstract leaves, as a large mission tree is built.  For each it
measures, as the median of ``--repeat`` runs (default 3): the import (XML to RS text),
the parse and static check of that text, and the exploration of the LTS (compile
included); it prints the states and transitions, the rate, and which phase dominates.
There is no peer: no other behaviour-tree tool answers these questions.

Run with ``python -m bench --only bt`` (options after ``--``: ``--nodes``, ``--repeat``).
"""

from __future__ import annotations

import argparse
import gc
import random
import statistics
import time
from pathlib import Path

from robotschemas.bt.importer import import_tree
from robotschemas.loader import check, explore_definition, parse_text

__all__ = ["generate", "main", "measure"]

EXAMPLES = Path(__file__).resolve().parents[1] / "examples" / "bt"


def generate(nodes: int, seed: int = 0) -> str:
    """A tree of about ``nodes`` nodes (XML), the same for the same seed."""
    rnd = random.Random(seed)
    count = [0]

    def node(budget: int, depth: int) -> str:
        count[0] += 1
        if budget <= 1 or depth > 12:
            return f"<Leaf{count[0] % 40}/>"
        kind = rnd.choice(["Sequence", "Sequence", "Fallback", "Fallback", "Inverter",
                           "Retry", "Repeat", "Timeout", "Reactive"])
        if kind in ("Inverter", "Retry", "Repeat", "Timeout"):
            inner = node(budget - 1, depth + 1)
            attrs = {"Retry": ("RetryUntilSuccessful", ' num_attempts="2"'),
                     "Repeat": ("Repeat", ' num_cycles="2"'),
                     "Timeout": ("Timeout", ' msec="500"'),
                     "Inverter": ("Inverter", "")}[kind]
            return f"<{attrs[0]}{attrs[1]}>{inner}</{attrs[0]}>"
        tag = "ReactiveSequence" if kind == "Reactive" else kind
        n = rnd.randint(2, 4)
        parts = []
        left = budget - 1
        for i in range(n):
            share = left // (n - i)
            parts.append(node(share, depth + 1) if tag != "ReactiveSequence" or i == n - 1
                         else node(1, depth + 1))
            left -= share
        return f"<{tag}>{''.join(parts)}</{tag}>"

    budget = nodes
    while True:
        count[0] = 0
        rnd.seed(seed)
        body = node(budget, 0)
        if count[0] >= nodes:
            break
        budget += max(1, nodes - count[0])
    return (f'<root BTCPP_format="4" main_tree_to_execute="Big">\n'
            f'<BehaviorTree ID="Big">{body}</BehaviorTree>\n</root>\n')


def measure(xml: str, name: str, options: dict[str, object], repeat: int
            ) -> dict[str, float]:
    """Median CPU seconds of import, parse + check and exploration (after one untimed
    import, so that the parser's tables are built); states, transitions."""
    import_tree("bench.xml", xml, options)
    times: dict[str, list[float]] = {"import": [], "check": [], "explore": []}
    states = transitions = 0
    clock = time.process_time
    for _ in range(repeat):
        gc.collect()
        t0 = clock()
        rs = import_tree("bench.xml", xml, options)
        t1 = clock()
        prog = parse_text(rs, "bench.rs")
        assert check(prog).ok
        t2 = clock()
        times["import"].append(t1 - t0)
        times["check"].append(t2 - t1)
    for _ in range(repeat):
        gc.collect()  # the last exploration's states are garbage: not timed
        t2 = clock()
        exp = explore_definition(prog, name)
        t3 = clock()
        times["explore"].append(t3 - t2)
        states, transitions = exp.lts.num_states, exp.lts.num_transitions
        del exp
    out = {k: statistics.median(v) for k, v in times.items()}
    out["states"], out["transitions"] = states, transitions
    out["nodes"] = xml.count("<") - xml.count("</") - 3  # elements of the tree itself
    return out


def _report(what: str, m: dict[str, float]) -> None:
    total = m["import"] + m["check"] + m["explore"]
    phases = {k: m[k] for k in ("import", "check", "explore")}
    top = max(phases, key=lambda k: phases[k])
    print(f"{what}: {int(m['nodes'])} XML elements, {int(m['states']):,} states, "
          f"{int(m['transitions']):,} transitions")
    print(f"  import {m['import'] * 1000:8.1f} ms   parse+check {m['check'] * 1000:8.1f} ms"
          f"   explore {m['explore'] * 1000:9.1f} ms   total {total:6.2f} s (CPU)")
    rate = m["states"] / m["explore"] if m["explore"] else 0.0
    print(f"  {rate:,.0f} states/s; {top} dominates ({phases[top] / total:.0%} of the time)")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m bench.bench_bt", description=__doc__)
    ap.add_argument("--nodes", type=int, default=1000)
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args(argv)
    patrol = (EXAMPLES / "patrol.xml").read_text()
    _report("examples/bt/patrol.xml Patrol (median of "
            f"{args.repeat})", measure(patrol, "Patrol", {}, args.repeat))
    big = generate(args.nodes)
    _report(f"generated tree of {args.nodes} nodes (median of {args.repeat})",
            measure(big, "Big", {}, args.repeat))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
