"""The behaviour-tree part of ``make demo``: the trees of ``examples/bt`` imported,
analysed, and two of them run on the kernel with Python leaves, one run drawn.

``python -m robotschemas.bt.demo [OUTDIR]`` runs it alone.
"""

from __future__ import annotations

import os
import sys
import time
from dataclasses import dataclass

from rich.console import Console
from rich.table import Table

from ..kernel.run import run_file
from ..loader import explore_definition, read_source
from ..semantics.analysis import analyse

__all__ = ["TREES", "Tree", "main", "show"]


@dataclass(frozen=True)
class Tree:
    file: str
    name: str
    models: str | None = None
    leaves: str | None = None
    seed: int = 0
    about: str = ""


TREES = (
    Tree("fetch.xml", "Fetch", leaves="fetch_leaves.py",
         about="doors, retries, a timeout, two uses of a subtree"),
    Tree("patrol.xml", "Patrol", about="reactive nodes, WhileDoElse, a parallel"),
    Tree("patrol.xml", "Sweep", about="ParallelAll, KeepRunningUntilFailure, Repeat"),
    Tree("blackboard.xml", "Cell", about="scripts on the blackboard, evaluated"),
    Tree("format3.xml", "Greet", about="format 3"),
    Tree("dock.xml", "GoToDock", models="dock_models.xml", leaves="dock_leaves.py",
         seed=1, about="Nav2's nodes, with a models file"),
)


def _yes(v: bool | None) -> str:
    return "?" if v is None else ("yes" if v else "no")


def show(console: Console, examples: str, out: str) -> None:
    """Analyse every tree of ``examples`` (the ``examples/bt`` folder); run the ones
    with leaves; draw the run of the first into ``out``."""
    table = Table()
    for col in ("tree", "states", "can succeed", "can abort", "must terminate",
                "seconds", "what it shows"):
        table.add_column(col)
    began = time.perf_counter()
    for t in TREES:
        path = os.path.join(examples, t.file)
        options = {"models": [os.path.join(examples, t.models)] if t.models else []}
        with open(path, encoding="utf-8") as f:
            source = read_source(path, f.read(), options)
        a = analyse(explore_definition(source.program, t.name))
        table.add_row(f"{t.file} {t.name}", str(a.states), _yes(a.can_succeed),
                      _yes(a.can_abort), _yes(a.must_terminate),
                      f"{time.perf_counter() - began:.1f}", t.about)
        began = time.perf_counter()
    console.print(table)
    os.makedirs(out, exist_ok=True)
    for t in TREES:
        if t.leaves is None:
            continue
        path = os.path.join(examples, t.file)
        options = {"models": [os.path.join(examples, t.models)] if t.models else []}
        r = run_file(path, t.name, schemas=os.path.join(examples, t.leaves), seed=t.seed,
                     options=options)
        line = (f"rs run examples/bt/{t.file} {t.name}"
                + (f" --models examples/bt/{t.models}" if t.models else "")
                + f" --schemas examples/bt/{t.leaves}: {r.status} at t={r.time:g} "
                f"({r.events} events)")
        picture = os.path.join(out, f"{t.name.lower()}.svg")
        try:
            from ..viz.timeline import draw_timeline

            draw_timeline(r.trace, picture)
            line += f"; timeline {picture}"
        except Exception as e:  # pragma: no cover - matplotlib missing or broken
            line += f" (no timeline: {e})"
        console.print(line)


def main(argv: list[str] | None = None) -> int:
    args = sys.argv[1:] if argv is None else argv
    out = args[0] if args else os.path.join("out", "bt")
    here = os.path.join(os.getcwd(), "examples", "bt")
    show(Console(), here, out)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
