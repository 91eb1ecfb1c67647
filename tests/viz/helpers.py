"""Helpers shared by the view's tests: example runs, a decoder of the page's event
encoding, and counterexample files made from real LTS paths."""

from __future__ import annotations

import functools
from pathlib import Path
from typing import Any

from robotschemas.kernel import RunResult, Trace
from robotschemas.kernel.demo import EXAMPLES, Example, examples_dir, run_example
from robotschemas.loader import explore_definition, parse_text, resolve_target
from robotschemas.semantics.lts import TAU, TICK
from robotschemas.viz.web.data import FIELDS, KINDS
from robotschemas.viz.web.tree import TreeNode, plan_tree

ROBOTS = examples_dir()


@functools.cache
def example_run(name: str) -> tuple[Example, RunResult]:
    (ex,) = [e for e in EXAMPLES if e.name == name]
    return ex, run_example(ex)


def example_tree(name: str) -> list[TreeNode]:
    ex, r = example_run(name)
    prog = parse_text((ROBOTS / ex.plan).read_text(encoding="utf-8"), str(ROBOTS / ex.plan))
    model, term = resolve_target(prog, ex.definition, None, results=True)
    return plan_tree(model, term, r.trace.sites)


def save_example(name: str, folder: Path) -> Path:
    """The example's trace saved in ``folder`` (its program path stays absolute)."""
    _, r = example_run(name)
    path = folder / f"{name}.json"
    r.trace.save(path)
    return path


def decode(data: dict[str, Any]) -> list[dict[str, Any]]:
    """The events of page data, back as trace dicts (the page script's reading)."""
    vals, flat = data["vals"], data["ev"]
    extra = {i: vals[j] for i, j in data["extra"]}
    out: list[dict[str, Any]] = []
    pos = 0
    while pos < len(flat):
        kind = KINDS[flat[pos]]
        e: dict[str, Any] = {"kind": kind, "t": flat[pos + 1]}
        for k, name in enumerate(FIELDS[kind]):
            raw = flat[pos + 2 + k]
            if name in ("id", "parent", "site", "by"):
                e[name] = None if raw < 0 else raw
            elif name == "visible":
                e[name] = raw == 1
            else:
                e[name] = None if raw < 0 else vals[raw]
        e.update(extra.get(len(out), {}))
        out.append(e)
        pos += 2 + len(FIELDS[kind])
    return out


def lasso(program: str, name: str) -> tuple[list[str], int]:
    """Labels of a lasso of definition ``name``'s LTS (a path to a state on a cycle,
    then the cycle) and where its cycle starts: found by depth-first search."""
    lts = explore_definition(program, name).lts
    succ = lts.successors()
    on_stack: dict[int, int] = {}
    path: list[tuple[int, str]] = []

    def dfs(s: int) -> tuple[list[str], int] | None:
        on_stack[s] = len(path)
        for a, t in succ[s]:
            label = lts.labels[a]
            if t in on_stack:
                labels = [x for _, x in path] + [label]
                return labels, on_stack[t]
            path.append((s, label))
            found = dfs(t)
            if found:
                return found
            path.pop()
        del on_stack[s]
        return None

    found = dfs(lts.initial)
    assert found is not None, "no cycle"
    return found


def counterexample(program_path: Path, name: str, prop: str, labels: list[str],
                   loop_start: int | None, subterms: list[str]) -> Trace:
    """A counterexample file in the format ``rs verify --counterexample`` writes: the
    header's ``counterexample`` with every step, and the observable steps as events."""
    text = program_path.read_text(encoding="utf-8")
    import hashlib

    ticks = 0
    steps = []
    events: list[dict[str, Any]] = []
    for k, label in enumerate(labels):
        if label == TICK:
            ticks += 1
        steps.append({"label": label, "subterm": subterms[k % len(subterms)], "t": ticks})
        if label in (TAU, TICK):
            continue
        if "?" in label:
            port, _, value = label.partition("?")
            events.append({"kind": "input", "t": ticks, "port": port, "value": int(value)})
        elif "!" in label:
            port, _, value = label.partition("!")
            events.append({"kind": "output", "t": ticks, "port": port, "value": int(value)})
        else:
            via, _, value = label.rpartition(".")
            events.append({"kind": "transfer", "t": ticks, "via": via, "value": int(value),
                           "visible": True})
    events.append({"kind": "stop", "t": ticks, "status": "running",
                   "reason": "counterexample"})
    cut = len(labels) if loop_start is None else loop_start
    header = {
        "program": str(program_path), "definition": name, "term": name,
        "source_sha256": hashlib.sha256(text.encode()).hexdigest(), "status": "running",
        "reason": "counterexample", "time": ticks, "ins": [], "outs": [],
        "counterexample": {"property": prop, "kind": "finite" if loop_start is None
                           else "lasso", "prefix": labels[:cut], "cycle": labels[cut:],
                           "loop_start": loop_start, "steps": steps},
    }
    return Trace(header, events=events)
