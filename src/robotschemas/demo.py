"""``make demo``: the main jobs of robotschemas on the paper's examples.

1. the paper transcribed (``examples/paper.rs``) is checked and summarised;
2. the examples made closed (``examples/closed.rs``) are explored and analysed, and one
   LTS is drawn;
3. the plans of ``examples/robots`` run on the kernel in virtual time;
4. the paper's algebraic laws are checked against the semantics (the quick tier, with
   the settings of ``rs laws --tier quick``), and one claimed equation is shown to fail
   with a replayed witness, explained in words;
5. the behaviour trees of ``examples/bt`` (BehaviorTree.CPP XML) are imported,
   analysed, and run with Python leaves, one run drawn;
6. the robot runs are written as pages for the browser, with a screenshot of each in
   ``docs/images`` (when headless Chromium is there).
7. the requirements of the paper's examples (``examples/requirements.rs``) are proved
   with ``rs verify``, and one that does not hold is shown with its counterexample.

Run with ``python -m robotschemas.demo [OUTDIR]`` (default ``out/``).
"""

from __future__ import annotations

import os
import shutil
import sys
import time
from pathlib import Path

from rich.console import Console
from rich.table import Table

from .algebra.laws import LAWS
from .algebra.report import counts_sentence, verdict_word
from .algebra.runner import Settings, available_cores, check_laws
from .cli.common import print_table
from .cli.syntax_cmds import definition_summary
from .equivalence import compare
from .loader import explore_definition, explore_term
from .semantics.analysis import analyse
from .syntax.check import check_program
from .syntax.parser import parse_program
from .viz.dot import lts_to_dot, render_svg

__all__ = ["main"]

HERE = os.path.dirname(os.path.abspath(__file__))


def _examples_dir() -> str:
    for cand in (os.path.join(os.getcwd(), "examples"),
                 os.path.join(HERE, "..", "..", "examples")):
        if os.path.isfile(os.path.join(cand, "paper.rs")):
            return os.path.abspath(cand)
    raise SystemExit("demo: cannot find the examples/ folder (run it from the project)")


def _yes(v: bool | None) -> str:
    return "?" if v is None else ("yes" if v else "no")


def paper(console: Console, examples: str) -> None:
    path = os.path.join(examples, "paper.rs")
    with open(path, encoding="utf-8") as f:
        text = f.read()
    result = check_program(parse_program(text, path))
    errors = len(result.errors)
    console.rule("[bold]1. The paper, transcribed")
    console.print(f"rs check {os.path.relpath(path)}: "
                  f"{'ok' if not errors else f'{errors} errors'}, "
                  f"{len(result.model.definitions())} definitions")
    table = Table(show_lines=False)
    for col in ("definition", "ports in | out", "results", "operators"):
        table.add_column(col)
    for row in definition_summary(result.model):
        head = row["name"] + (f"[{', '.join(row['params'])}]" if row["params"] else "")
        table.add_row(head, f"{', '.join(row['ins']) or '-'} | {', '.join(row['outs']) or '-'}",
                      ", ".join(row["results"]) or "-", " ".join(row["operators"]))
    print_table(console, table)


def analysis(console: Console, examples: str, out: str) -> None:
    path = os.path.join(examples, "closed.rs")
    with open(path, encoding="utf-8") as f:
        text = f.read()
    prog = parse_program(text, path)
    console.rule("[bold]2. Meaning and analysis (timed semantics)")
    table = Table()
    for col in ("plan", "states", "transitions", "can succeed", "can abort",
                "can get stuck", "must terminate", "states/s"):
        table.add_column(col)
    for name in ("Relay15", "Both16", "Ring3", "Machine24", "Plan13", "Plan29", "Alarm37"):
        exp = explore_definition(prog, name)
        a = analyse(exp)
        rate = f"{exp.lts.num_states / exp.seconds:,.0f}" if exp.seconds else "-"
        table.add_row(name, str(a.states), str(a.transitions), _yes(a.can_succeed),
                      _yes(a.can_abort), _yes(a.can_get_stuck), _yes(a.must_terminate), rate)
    print_table(console, table)
    both = explore_definition(prog, "Both16")
    ticks = _ticks_before_writes(both)
    console.print(f"(16): on every path T1 writes a and T2 writes b after "
                  f"{_ticks_text(ticks)}: their last processes start at the same tick.")
    relay = explore_definition(prog, "Relay15")
    dot = lts_to_dot(relay.lts, "Relay15", relay.describe)
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(out, "relay15.dot"), "w", encoding="utf-8") as f:
        f.write(dot)
    if shutil.which("dot"):
        with open(os.path.join(out, "relay15.svg"), "w", encoding="utf-8") as f:
            f.write(render_svg(dot))
        console.print(f"drew the LTS of (15) as {os.path.join(out, 'relay15.svg')}")
    else:
        console.print(f"wrote {os.path.join(out, 'relay15.dot')} (install graphviz to get "
                      "the SVG)")


def _ticks_text(ticks: set[int]) -> str:
    """``{3}`` -> ``3 ticks``; ``{1, 2}`` -> ``1 or 2 ticks``; ``{1}`` -> ``1 tick``.

    >>> _ticks_text({3}), _ticks_text({1}), _ticks_text({2, 1})
    ('3 ticks', '1 tick', '1 or 2 ticks')
    """
    if not ticks:
        return "no tick at all (neither is written)"
    shown = sorted(ticks)
    numbers = ", ".join(str(t) for t in shown[:-1]) + (" or " if len(shown) > 1 else "")
    return f"{numbers}{shown[-1]} tick{'s' * (shown != [1])}"


def _ticks_before_writes(exp) -> set[int]:  # type: ignore[no-untyped-def]
    """Tick counts at which a or b is written, over all paths (small LTSs only)."""
    lts = exp.lts
    succ = lts.successors()
    found: set[int] = set()
    seen = set()
    stack = [(lts.initial, 0)]
    while stack:
        s, ticks = stack.pop()
        if (s, ticks) in seen or ticks > 10:
            continue
        seen.add((s, ticks))
        for a, t in succ[s]:
            label = lts.labels[a]
            if label in ("a!1", "b!1"):
                found.add(ticks)
            stack.append((t, ticks + (label == "tick")))
    return found


def algebra(console: Console) -> None:
    settings = Settings(tier="quick")
    console.rule(f"[bold]4. The paper's algebra, checked ({settings.command()}; rs laws "
                 "for the full family)")
    began = time.perf_counter()
    jobs = available_cores()
    console.print(f"{len(LAWS)} laws, {settings.describe()}, in {jobs} processes ...")

    def said(r, p) -> None:  # type: ignore[no-untyped-def]
        if p.done % 10 == 0 and p.remaining is not None and p.done < p.total:
            console.print(f"  {p.done}/{p.total} laws decided, about "
                          f"{p.remaining:.0f} s left")

    results = check_laws(LAWS, settings, jobs=jobs, on_result=said)
    table = Table()
    for col in ("law", "equation", "paper", "strong bisimilarity", "agrees"):
        table.add_column(col)
    for r in results:
        agree = r.confirmed("strong")
        style = {True: "green", False: "bold red", None: "yellow"}[agree]
        table.add_row(r.law.name, f"{r.law.lhs} = {r.law.rhs}",
                      "=" if r.law.claim == "equal" else "No",
                      verdict_word(r, "strong"),
                      f"[{style}]{ {True: 'yes', False: 'NO', None: '?'}[agree] }[/]")
    print_table(console, table)
    console.print(f"Under strong bisimilarity: {counts_sentence(results)} "
                  f"({settings.describe()}; {time.perf_counter() - began:.0f} s). "
                  "docs/laws.md has every counterexample (and the full tier).")
    console.rule("[bold]One claimed equation that fails")
    program = "port a, b\n"
    left, right = "INF # NULL", "INF ## NULL ## INF"
    a = explore_term(program, left).lts
    b = explore_term(program, right).lts
    result = compare(a, b, "strong")
    w = result.witness
    console.print(f"(28) says A # B = A ## B ## A.  With A = INF and B = NULL:\n"
                  f"  rs equal -e '{left}' -e '{right}'  ->  "
                  f"{'equal' if result.equal else 'NOT equal'}")
    if w is not None:
        console.print(f"  witness: {', '.join(w.trace) or '(empty)'}   formula {w.formula} "
                      f"(holds on the {'left' if w.holds_in == 0 else 'right'} only; "
                      "replayed on both)")
        console.print(f"  {w.explanation}")
        console.print(
            "  In words: INF # NULL ends ok at once, because NULL ends and kills INF. On the "
            "right, NULL ## INF also ends at once, killing its INF; but that INF is the same "
            "SI as the outer one (Definition 7), so the outer INF is killed too and the "
            "whole ends abort: the paper's definition (28) gives a different status.")


def kernel(console: Console, out: str) -> None:
    try:
        from .kernel import demo as kdemo
    except ImportError:
        return
    run = getattr(kdemo, "run_examples", None)
    if run is None:
        return
    console.rule("[bold]3. Plans running on the kernel (virtual time)")
    began = time.perf_counter()
    rows = run(os.path.join(out, "robots"), formats=("svg",))
    about = {ex.name: ex.about for ex in kdemo.EXAMPLES}
    table = Table()
    for col in ("example", "status", "virtual time", "events", "what it shows", "timeline"):
        table.add_column(col)
    for name, status, t, events in rows:
        table.add_row(name, status, f"{t:g}", str(events), about.get(name, ""),
                      os.path.join(out, "robots", f"{name}.svg"))
    print_table(console, table)
    console.print(f"{len(rows)} plans ran in {time.perf_counter() - began:.1f} s of wall time")


def behaviour_trees(console: Console, examples: str, out: str) -> None:
    from .bt.demo import show

    console.rule("[bold]5. Behaviour trees (BehaviorTree.CPP XML) imported as RS")
    show(console, os.path.join(examples, "bt"), os.path.join(out, "bt"))


def view(console: Console, out: str) -> None:
    """The robot examples' pages for the browser, and their screenshots in docs/images."""
    try:
        from .kernel import demo as kdemo
    except ImportError:
        return
    console.rule("[bold]6. The runs in the browser (rs view)")
    began = time.perf_counter()
    images = os.path.join(os.path.dirname(_examples_dir()), "docs", "images")
    pages, note = kdemo.write_pages(os.path.join(out, "view"), images)
    pages.append(Path(_lts_page(os.path.join(out, "view"), images if not note else None)))
    console.print(f"wrote {len(pages)} pages into {os.path.join(out, 'view')}/ "
                  f"({time.perf_counter() - began:.1f} s); open one in a browser, e.g. "
                  f"{pages[0] if pages else ''}")
    if note:
        console.print(f"[yellow]note:[/] {note}; the pages are written all the same")
    else:
        console.print(f"screenshots of each page in {images}/view-*.png")


def _lts_page(folder: str, images: str | None) -> str:
    """The LTS page of (15) with the path of a run of it (and its screenshot)."""
    from .kernel import run
    from .kernel.conform import trace_labels
    from .viz.web.browser import screenshots
    from .viz.web.lts import lts_data, path_through
    from .viz.web.page import page_html, write_page

    path = os.path.join(_examples_dir(), "closed.rs")
    with open(path, encoding="utf-8") as f:
        text = f.read()
    steps, status, _ = trace_labels(run(text, "Relay15", inputs=["p=1@1"]).trace)
    exp = explore_definition(text, "Relay15")
    walk, _ = path_through(exp.lts, [s.label for s in steps], observable=True, status=status)
    data = lts_data(exp, "LTS of Relay15 (examples/closed.rs)", path=walk, notes=[
        "the path of rs run examples/closed.rs Relay15 --input p=1@1"])
    page = os.path.join(folder, "lts-relay15.html")
    write_page(page, page_html(data))
    if images is not None:
        screenshots([(page, os.path.join(images, "view-lts-relay15.png"))], height=760)
    return page


def requirements(console: Console, examples: str) -> bool:
    """Prove every property declared in ``examples/requirements.rs``; show one that
    fails.  Whether all the declared ones hold."""
    from .verify import Property, declared, verify
    from .verify.counterexample import lines

    console.rule("[bold]7. Requirements, proved (rs verify examples/requirements.rs)")
    path = os.path.join(examples, "requirements.rs")
    with open(path, encoding="utf-8") as f:
        prog = parse_program(f.read(), path)
    table = Table()
    for col in ("property", "plan", "verdict", "method", "product states", "s"):
        table.add_column(col)
    props = declared(prog)
    every = True
    for plan in dict.fromkeys(p.plan for p in props):
        for v in verify(prog, plan, [p for p in props if p.plan == plan]).verdicts:
            every = every and v.holds is True
            word = {True: "[green]holds[/]", False: "[bold red]FAILS[/]",
                    None: "[yellow]inconclusive[/]"}[v.holds]
            table.add_row(v.prop.name, plan, word, v.method.split(":")[0],
                          f"{v.states:,}", f"{v.seconds:.2f}")
    console.print(table)
    race = "always (obstacle?_ -> eventually[<=0] @abort)"
    (v,) = verify(prog, "Plan29", [Property("race", "Plan29", race)]).verdicts
    console.print(f"One that fails: Plan29 |= {race}  ->  "
                  f"{'holds' if v.holds else 'FAILS'}")
    if v.counterexample is not None:
        console.print("\n".join(lines(v.counterexample)), markup=False, highlight=False)
        console.print("  In words: the sensors report the obstacle and the contact in "
                      "the same instant, and the goal condition takes its value first: "
                      "the move ends ok although an obstacle was seen.")
    return every


def main(argv: list[str] | None = None) -> int:
    args = sys.argv[1:] if argv is None else argv
    out = args[0] if args else "out"
    console = Console(soft_wrap=not sys.stdout.isatty())  # piped: lines are not cut
    examples = _examples_dir()
    began = time.perf_counter()
    paper(console, examples)
    analysis(console, examples, out)
    kernel(console, out)
    algebra(console)
    behaviour_trees(console, examples, out)
    view(console, out)
    proved = requirements(console, examples)
    console.rule(f"done in {time.perf_counter() - began:.0f} s; pictures in {out}/")
    return 0 if proved else 1


if __name__ == "__main__":
    raise SystemExit(main())
