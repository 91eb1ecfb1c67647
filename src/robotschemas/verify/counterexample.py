"""Counterexamples: the labelled steps of a violating run, the RS subterm that moves in
each, the text ``rs verify`` prints, the trace file, and a picture.

The subterm that moves in a step is found by comparing the states of the semantics
before and after it, part by part: the *leaves* of a state are its innermost running
processes (primitives, automata, abstract schemas); a leaf whose part of the state
changes has moved: it took the step, or ended in it (killed by a ``#`` that the step
ended, say).  Each is shown as the
analyser describes it (``IN[grasp]``, ``DELAY[2 left]``, ``OUT[ring, 1]``), with the
defined schema it runs in.  The environment's writes and reads, and ``tick`` when no
delay counts down, say so in words.

The trace file is the kernel's trace format (docs/kernel.md section 5), so that
``rs conform`` accepts it and ``rs run --replay`` takes the environment's inputs from
it; its header has a ``counterexample`` field with the steps (docs/properties.md).

Examples
--------
>>> from robotschemas.loader import resolve_target, parse_text
>>> from robotschemas.semantics.compile import Compiler
>>> from robotschemas.semantics.explore import successors
>>> model, term = resolve_target(parse_text("port a, b"), None, "IN[a]<v> : OUT[b, v]")
>>> succ = successors(Compiler(model).term(term), model, timed=False)
>>> (_, s1), = [m for m in succ.moves(succ.initial) if m[0] == "a?1"]
>>> moving(succ.initial, s1, "a?1"), moving(s1, succ.moves(s1)[0][1], "tau")
('the environment writes a', 'IN[a]')
"""

from __future__ import annotations

import hashlib
from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any

from ..expressions import Value
from ..semantics.core import ENDED, Node, State
from ..semantics.explore import RootState, describe_root
from ..semantics.lts import ABORT, OK, STATUS_NAMES, TICK
from ..semantics.sharing import SharedRef
from .formula import split_label
from .search import Lasso
from .space import STUTTER, Space
from .variables import label_value

__all__ = ["CexStep", "Counterexample", "build", "moving", "render_svg_dot", "to_trace"]


@dataclass(frozen=True)
class CexStep:
    label: str  # the label; "ok", "abort" or "stuck" for the step that stays at the end
    subterm: str
    t: int  # ticks before this step
    src: int
    dst: int


@dataclass
class Counterexample:
    """``steps`` lists the prefix, then (for a lasso) one pass of the cycle, which
    begins at index ``loop_start``."""

    kind: str
    steps: list[CexStep]
    loop_start: int | None
    end_status: str  # the status of the state the steps lead to
    states: dict[int, str]  # a description of every state on the run, by LTS id

    @property
    def prefix(self) -> list[str]:
        cut = len(self.steps) if self.loop_start is None else self.loop_start
        return [s.label for s in self.steps[:cut]]

    @property
    def cycle(self) -> list[str]:
        return [] if self.loop_start is None else [s.label for s in
                                                   self.steps[self.loop_start:]]

    def to_json(self) -> dict[str, Any]:
        """``{"kind", "prefix", "cycle"}`` as ``rs verify --json`` gives it."""
        return {"kind": self.kind, "prefix": self.prefix, "cycle": self.cycle}


def _leaves(st: Any, context: str, out: list[tuple[State, str]]) -> bool:
    """Add the innermost running processes of ``st`` to ``out``, each with the schema
    it runs in (a reference to a shared SI is no leaf: the SI itself is one, in its
    scope's table); whether ``st`` holds a process at all."""
    if not isinstance(st, tuple) or not st:
        return False
    head = st[0]
    if isinstance(head, SharedRef):
        return True
    if isinstance(head, Node):
        name = getattr(head, "schema", None)
        inner = name if isinstance(name, str) else context
        found = False
        for part in st[1:]:
            found = _leaves(part, inner, out) or found
        if not found:  # no process inside: st is a leaf
            out.append((st, context))
        return True
    if head is ENDED:
        return False
    found = False
    for part in st:  # a tuple of states (components, a sharing table)
        found = _leaves(part, context, out) or found
    return found


def _diff(before: Any, after: Any, context: str, out: list[tuple[State, str]]) -> None:
    """The leaves of ``before`` that move or end on the way to ``after``, found by
    walking both states in step: a part that stays is skipped, a part whose own data
    changes (a delay counting down) is a leaf that moved, and a part replaced by
    another (a sequence handing over, an end) moved or ended with everything in it."""
    if before is after or not isinstance(before, tuple) or not before or before == after:
        return
    head = before[0]
    if isinstance(head, SharedRef) or head is ENDED:
        return
    same = isinstance(after, tuple) and len(after) == len(before) and after and (
        after[0] is head if isinstance(head, Node) else not isinstance(after[0], Node))
    if not same:
        _leaves(before, context, out)
        return
    if isinstance(head, Node):
        name = getattr(head, "schema", None)
        inner = name if isinstance(name, str) else context
        found = len(out)
        holds = False
        for b, a in zip(before[1:], after[1:], strict=True):
            holds = _leaves(b, inner, []) or holds
            _diff(b, a, inner, out)
        if not holds and len(out) == found:  # a leaf whose own data changed
            out.append((before, context))
        return
    for b, a in zip(before, after, strict=True):  # a tuple of states
        _diff(b, a, context, out)


def _describe(leaf: State, context: str) -> str:
    node = leaf[0]
    text = str(node.describe(leaf))
    own = getattr(node, "schema_name", None)
    if context and context != own and not text.startswith(context):
        text += f" in {context}"
    return text


def moving(before: RootState, after: RootState, label: str,
           ports: tuple[str, ...] | None = None) -> str:
    """What moves in the step ``before --label--> after`` (module doc)."""
    if label in ("ok", "abort", "stuck"):
        return "the run has ended" if label != "stuck" else "nothing can happen any more"
    for sep, verb in (("?", "writes"), ("!", "reads")):
        if sep in label and "." not in label.split(sep)[0]:
            return f"the environment {verb} {label.split(sep)[0]}"
    found: list[tuple[State, str]] = []
    try:
        _diff(before[0], after[0], "", found)
    except RecursionError:
        return "(too deep to show)"
    moved: list[str] = []
    for leaf, context in found:
        text = _describe(leaf, context)
        if text not in moved:
            moved.append(text)
    head, sep, value = split_label(label)
    transfer = sep == "." and label not in ("tau", TICK)
    if transfer:
        moved.insert(0, f"the connection {head} carries {value}")
    if moved:
        return ", ".join(moved)
    if label == TICK:
        return "time passes"
    for port, old_v, new_v in zip(ports or (), before[1], after[1], strict=False):
        if old_v != new_v:  # a step that only fills or empties a slot of the plan
            return f"a process {'writes' if old_v is None else 'takes'} {port}"
    return "a value moves between two slots (a hidden connection)"


def _continuation(space: Space, s: int) -> str:
    status = space.statuses[s]
    return STATUS_NAMES[status] if status in (OK, ABORT) else "stuck"


def build(space: Space, lasso: Lasso) -> Counterexample:
    """The counterexample of ``lasso`` over ``space`` (with subterms when the space
    comes from a plan)."""
    raw = lasso.prefix + lasso.cycle
    steps: list[CexStep] = []
    ticks = 0
    have_roots = bool(space.roots)
    for src, a, dst in raw:
        label = _continuation(space, src) if a == STUTTER else space.labels[a]
        what = moving(space.roots[src], space.roots[dst], label, space.ports) \
            if have_roots else ""
        steps.append(CexStep(label, what, ticks, src, dst))
        if label == TICK:
            ticks += 1
    last = raw[-1][2] if raw else 0
    if lasso.kind == "lasso" and lasso.cycle:
        loop_start: int | None = len(lasso.prefix)
        last = lasso.cycle[0][0]
    else:
        loop_start = None
    status = STATUS_NAMES[space.statuses[last]]
    seen: dict[int, str] = {}
    for s in [0, *(d for _, _, d in raw)]:
        if s not in seen:
            seen[s] = describe_root(space.roots[s], space.ports) if have_roots else str(s)
    return Counterexample(lasso.kind, steps, loop_start, status, seen)


def lines(cex: Counterexample) -> Iterator[str]:
    """The counterexample as ``rs verify`` prints it."""
    n = len(cex.steps)
    if cex.kind == "finite":
        yield (f"  counterexample: a run of {n} step{'s' if n != 1 else ''} after which "
               "the property cannot hold any more, whatever comes next")
    else:
        cut = cex.loop_start if cex.loop_start is not None else n
        yield (f"  counterexample: {cut} step{'s' if cut != 1 else ''}, then a cycle of "
               f"{n - cut} repeated for ever")
    width = max((len(s.label) for s in cex.steps), default=5)
    for i, s in enumerate(cex.steps):
        if i == cex.loop_start:
            yield "    cycle:"
        yield f"    {i + 1:>3}  t={s.t:<3} {s.label:<{width}}  {s.subterm}"
    if not cex.steps:
        yield "    (at once, before any step)"
    yield f"    the run is then {cex.end_status}"


def _event_value(space: Space, step: CexStep, constants: dict[str, Value]) -> tuple[
        str, Value] | None:
    """The port and value of an observable step, from the states where they are."""
    label = step.label
    if space.roots and ("?" in label or "!" in label):
        port, sep, _ = label.partition("?" if "?" in label else "!")
        j = space.ports.index(port) if port in space.ports else -1
        if j >= 0:
            slots = space.roots[step.dst][1] if sep == "?" else space.roots[step.src][1]
            value = slots[j]
            if value is not None:
                return port, value
    head, sep, text = split_label(label)
    if sep != ".":
        return None
    value = label_value(text, constants)
    return head, value if value is not None else text


def to_trace(cex: Counterexample, space: Space, *, prop: str, program: str,
             definition: str | None, term: str, source: str | None,
             constants: dict[str, Value], ins: tuple[str, ...],
             outs: tuple[str, ...]) -> dict[str, Any]:
    """The trace file of ``cex`` (the kernel's format; module doc)."""
    events: list[dict[str, Any]] = []
    inputs: list[str] = []
    for step in cex.steps:
        label = step.label
        if label in ("tau", TICK, "ok", "abort", "stuck"):
            continue
        found = _event_value(space, step, constants)
        if found is None:
            continue
        port, value = found
        if "?" in label and "." not in label.split("?")[0]:
            events.append({"kind": "input", "t": step.t, "port": port, "value": value})
            inputs.append(f"{port}={value!r}@{step.t}")
        elif "!" in label and "." not in label.split("!")[0]:
            events.append({"kind": "output", "t": step.t, "port": port, "value": value})
        else:
            events.append({"kind": "transfer", "t": step.t, "via": port, "value": value,
                           "visible": True})
    end_t = sum(1 for s in cex.steps if s.label == TICK)
    status = cex.end_status
    events.append({"kind": "stop", "t": end_t, "status": status, "reason": "counterexample"})
    header = {
        "program": program, "definition": definition, "term": term,
        "source_sha256": hashlib.sha256(source.encode()).hexdigest() if source else None,
        "seed": None, "clock": "virtual", "time_scale": None, "until": None,
        "inputs": inputs, "status": status, "reason": "counterexample", "time": end_t,
        "bindings": {}, "ins": list(ins), "outs": list(outs), "sites": [], "waiting": [],
        "counterexample": {
            "property": prop, "kind": cex.kind, "prefix": cex.prefix, "cycle": cex.cycle,
            "loop_start": cex.loop_start,
            "steps": [{"label": s.label, "subterm": s.subterm, "t": s.t} for s in cex.steps],
        },
    }
    return {"format": "robotschemas-trace", "version": 1, **header, "events": events}


def _quote(text: str) -> str:
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'


def render_svg_dot(cex: Counterexample, title: str) -> str:
    """DOT text of the counterexample: the states of the run in a row, each step an
    edge labelled with its label and what moves, the cycle closing back."""
    out = [f"digraph {_quote(title)} {{", "  rankdir=LR;",
           '  node [shape=box, style=rounded, fontname="Helvetica", fontsize=9];',
           '  edge [fontname="Helvetica", fontsize=9];',
           f"  label={_quote(title)}; labelloc=t; fontname=\"Helvetica\";",
           '  start [shape=point, width=0.08];']
    nodes: list[int] = []
    for s in [cex.steps[0].src if cex.steps else 0, *(st.dst for st in cex.steps)]:
        if s not in nodes:
            nodes.append(s)
    for s in nodes:
        text = cex.states.get(s, str(s))
        short = text if len(text) <= 60 else text[:57] + "..."
        out.append(f"  n{s} [label={_quote(short)}, tooltip={_quote(text)}];")
    if nodes:
        out.append(f"  start -> n{nodes[0]};")
    for i, st in enumerate(cex.steps):
        colour = ', color="#cf222e", fontcolor="#cf222e"' if (
            cex.loop_start is not None and i >= cex.loop_start) else ""
        text = f"{i + 1}. {st.label}\n{st.subterm}" if st.subterm else f"{i + 1}. {st.label}"
        out.append(f"  n{st.src} -> n{st.dst} [label={_quote(text)}{colour}];")
    out.append("}")
    return "\n".join(out)
