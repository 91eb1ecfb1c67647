"""Shared helpers of the behaviour-tree tests: small trees as data, written as
BehaviorTree.CPP XML and built as py_trees trees, and both executions observed the same
way (the leaves' starts and ends, tick by tick, and the tree's status).

A tree is a tuple: ``("leaf", name)``, ``("seq", memory, kids)``, ``("sel", memory,
kids)``, ``("par", "all" | "one", kids)``, ``("inv" | "force_success" |
"force_failure", kid)``.  ``memory=False`` is the reactive node.
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field
from typing import Any

import py_trees
from hypothesis import strategies as st

from robotschemas.bt.runtime import Script, scripted_leaves
from robotschemas.kernel import run
from robotschemas.loader import translate

Tree = tuple[Any, ...]
Event = tuple[int, str, str]  # tick, leaf, "start" | "end:success" | "end:failure" | "end"

XML_TAG = {("seq", True): "Sequence", ("seq", False): "ReactiveSequence",
           ("sel", True): "Fallback", ("sel", False): "ReactiveFallback"}
DECORATOR = {"inv": "Inverter", "force_success": "ForceSuccess",
             "force_failure": "ForceFailure"}


def wrap(tree_xml: str, tree_id: str = "T") -> str:
    return (f'<root BTCPP_format="4" main_tree_to_execute="{tree_id}">\n'
            f'<BehaviorTree ID="{tree_id}">\n{tree_xml}\n</BehaviorTree>\n</root>\n')


def to_xml(t: Tree) -> str:
    kind = t[0]
    if kind == "leaf":
        return f"<{t[1]}/>"
    if kind in ("seq", "sel"):
        inner = "".join(to_xml(k) for k in t[2])
        return f"<{XML_TAG[kind, t[1]]}>{inner}</{XML_TAG[kind, t[1]]}>"
    if kind == "par":
        counts = 'success_count="-1" failure_count="1"' if t[1] == "all" else \
            'success_count="1" failure_count="1"'
        return f"<Parallel {counts}>{''.join(to_xml(k) for k in t[2])}</Parallel>"
    return f"<{DECORATOR[kind]}>{to_xml(t[1])}</{DECORATOR[kind]}>"


# ------------------------------------------------------------------ py_trees side

Path = tuple[tuple[int, int, bool], ...]  # (composite, child index, concurrent?)


@dataclass
class Recorder:
    """What the py_trees run did: events, and *ties*: a tick where the order of two
    things that happen in it is not fixed in RS, so that RS may do them the other way
    round: a leaf halted in the very tick its script would have ended it (RS ends it),
    or two leaves of concurrent branches (of a Parallel, or the re-checked children and
    the running child of a reactive node) that both end by themselves in one tick."""

    scripts: dict[str, list[Script]]
    tick: int = 0
    events: list[Event] = field(default_factory=list)
    ties: int = 0
    activations: Counter[str] = field(default_factory=Counter)
    ends: dict[int, list[Path]] = field(default_factory=dict)
    composites: int = 0

    def concurrent_ends(self) -> int:
        found = 0
        for paths in self.ends.values():
            for i, a in enumerate(paths):
                for b in paths[i + 1:]:
                    found += _concurrent(a, b)
        return found


def _concurrent(a: Path, b: Path) -> bool:
    for x, y in zip(a, b, strict=False):
        if x[0] != y[0]:
            return False
        if x[1] != y[1]:
            return x[2]
    return False


class ScriptedLeaf(py_trees.behaviour.Behaviour):  # type: ignore[misc]
    def __init__(self, name: str, rec: Recorder, path: Path) -> None:
        super().__init__(name)
        self.rec = rec
        self.path = path
        self.started = 0
        self.script = Script("success")

    def initialise(self) -> None:
        k = self.rec.activations[self.name]
        self.rec.activations[self.name] += 1
        plan = self.rec.scripts[self.name]
        self.script = plan[min(k, len(plan) - 1)]
        self.started = self.rec.tick
        self.rec.events.append((self.rec.tick, self.name, "start"))

    def update(self) -> py_trees.common.Status:
        if self.rec.tick - self.started >= self.script.ticks:
            ok = self.script.outcome == "success"
            return py_trees.common.Status.SUCCESS if ok else py_trees.common.Status.FAILURE
        return py_trees.common.Status.RUNNING

    def terminate(self, new_status: py_trees.common.Status) -> None:
        if new_status == py_trees.common.Status.INVALID:
            if self.status == py_trees.common.Status.RUNNING:
                if self.started + self.script.ticks == self.rec.tick:
                    self.rec.ties += 1
                self.rec.events.append((self.rec.tick, self.name, "end"))
        else:
            self.rec.events.append((self.rec.tick, self.name,
                                    f"end:{new_status.value.lower()}"))
            self.rec.ends.setdefault(self.rec.tick, []).append(self.path)


def to_pytrees(t: Tree, rec: Recorder, path: Path = ()) -> py_trees.behaviour.Behaviour:
    kind = t[0]
    if kind == "leaf":
        return ScriptedLeaf(t[1], rec, path)
    rec.composites += 1
    me = rec.composites
    if kind in ("seq", "sel", "par"):
        conc = kind == "par" or not t[1]
        kids = [to_pytrees(k, rec, (*path, (me, i, conc))) for i, k in enumerate(t[2])]
        if kind == "seq":
            return py_trees.composites.Sequence("seq", memory=t[1], children=kids)
        if kind == "sel":
            return py_trees.composites.Selector("sel", memory=t[1], children=kids)
        policy = py_trees.common.ParallelPolicy.SuccessOnAll(synchronise=True) \
            if t[1] == "all" else py_trees.common.ParallelPolicy.SuccessOnOne()
        return py_trees.composites.Parallel("par", policy=policy, children=kids)
    cls = {"inv": py_trees.decorators.Inverter,
           "force_success": py_trees.decorators.FailureIsSuccess,
           "force_failure": py_trees.decorators.SuccessIsFailure}[kind]
    return cls(name=kind, child=to_pytrees(t[1], rec, (*path, (me, 0, False))))


def run_pytrees(t: Tree, scripts: dict[str, list[Script]], limit: int = 200
                ) -> tuple[str, int, list[Event], int]:
    """Tick the py_trees translation once per time unit until it ends: its status,
    the tick it ended at, the leaves' events, and the ties."""
    rec = Recorder(scripts)
    root = to_pytrees(t, rec)
    status = "running"
    for tick in range(limit):
        rec.tick = tick
        root.tick_once()
        if root.status in (py_trees.common.Status.SUCCESS, py_trees.common.Status.FAILURE):
            status = "ok" if root.status == py_trees.common.Status.SUCCESS else "abort"
            break
    return status, rec.tick, rec.events, rec.ties + rec.concurrent_ends()


# ------------------------------------------------------------------ RS side

def run_kernel(t: Tree, scripts: dict[str, list[Script]], limit: int = 200
               ) -> tuple[str, float, list[Event]]:
    """Import the XML of ``t``, run it in the kernel with the scripted leaves."""
    text = translate("t.xml", wrap(to_xml(t)), {})
    r = run(text, "T", schemas=scripted_leaves(scripts), until=limit)
    events: list[Event] = []
    names: dict[int, str] = {}
    for e in r.trace.events():
        if e["kind"] == "create" and e["name"] in scripts:
            names[e["id"]] = e["name"]
            events.append((int(e["t"]), e["name"], "start"))
        elif e["kind"] == "end" and e["id"] in names:
            if e["cause"] == "killed":
                events.append((int(e["t"]), names[e["id"]], "end"))
            else:
                ok = "success" if e["status"] == "ok" else "failure"
                events.append((int(e["t"]), names[e["id"]], f"end:{ok}"))
    return r.status, r.time, events


def by_tick(events: list[Event]) -> list[tuple[int, list[tuple[str, str]]]]:
    """Events grouped by tick, each tick's events as a sorted list (within one tick RS
    orders only what causes what)."""
    ticks: dict[int, list[tuple[str, str]]] = {}
    for t, leaf, what in events:
        ticks.setdefault(t, []).append((leaf, what))
    return [(t, sorted(v)) for t, v in sorted(ticks.items())]


# ------------------------------------------------------------------ generated trees

def _instant_leaf(draw: Any, names: Any) -> Tree:
    return ("leaf", draw(names))


@st.composite
def trees(draw: Any, depth: int = 3) -> tuple[Tree, dict[str, list[Script]]]:
    """A tree over the nodes BehaviorTree.CPP and py_trees share, and the leaves'
    scripts.  In a reactive node (as BehaviorTree.CPP requires: it throws when a second
    child runs) only one child may take time; the others are leaves that end at once."""
    counter = [0]
    scripts: dict[str, list[Script]] = {}

    def new_leaf(instant: bool) -> Tree:
        counter[0] += 1
        name = f"L{counter[0]}"
        ticks = st.just(0) if instant else st.integers(0, 3)
        plan = draw(st.lists(st.builds(Script, st.sampled_from(["success", "failure"]),
                                       ticks), min_size=1, max_size=4))
        scripts[name] = plan
        return ("leaf", name)

    def node(d: int, instant: bool) -> Tree:
        if d == 0 or instant or draw(st.integers(0, 3)) == 0:
            return new_leaf(instant)
        kind = draw(st.sampled_from(["seq", "seq", "sel", "sel", "par", "inv",
                                     "force_success", "force_failure"]))
        if kind in DECORATOR:
            return (kind, node(d - 1, False))
        n = draw(st.integers(1, 3))
        if kind == "par":
            return ("par", draw(st.sampled_from(["all", "one"])),
                    tuple(node(d - 1, False) for _ in range(n)))
        memory = draw(st.booleans())
        if memory:
            return (kind, True, tuple(node(d - 1, False) for _ in range(n)))
        running = draw(st.integers(0, n - 1))
        return (kind, False, tuple(node(d - 1, False) if i == running else new_leaf(True)
                                   for i in range(n)))

    tree = node(depth, False)
    return tree, scripts
