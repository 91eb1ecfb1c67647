"""The LTS page of a small plan, with the path of a trace through it.

A plan whose LTS has at most ``max_drawn`` states is drawn as it is.  Past that bound
it is drawn minimised, modulo strong bisimilarity or, if that is still too large,
branching bisimilarity (which keeps status and what the environment can see), with
a note saying so; past that, the page says how large the LTS is and draws nothing.

A trace's path: a counterexample of ``rs verify`` lists every step, ``tau`` and
``tick`` included, and its path is found label by label; a kernel trace gives only
its observable labels (those ``rs conform`` checks) and the path between them may take
any ``tau`` steps.  Either way the first path found (breadth first) that ends in a
state of the trace's status is drawn; in a minimised LTS it is drawn through the
classes of its states.

Examples
--------
>>> from ...loader import explore_term
>>> exp = explore_term("port a, b", "IN[a]<v> : OUT[b, v]")
>>> data = lts_data(exp, "relay")
>>> data["lts"]["initial"], len(data["lts"]["states"]) == exp.lts.num_states
(0, True)
>>> path_through(exp.lts, ["a?1", "b!1"], observable=True, status="ok")[0]
[(0, 'a?1', 2), (2, 'tau', 4), (4, 'tau', 8), (8, 'b!1', 11)]
"""

from __future__ import annotations

from collections import deque
from typing import Any

import numpy as np

from ...equivalence.minimize import partition, quotient
from ...semantics.explore import Exploration
from ...semantics.lts import LTS, STATUS_NAMES, TAU
from .layout import layered

__all__ = ["MAX_DRAWN", "MAX_SEARCH", "lts_data", "path_through"]

#: states drawn at most (past it: the minimised LTS, or a message)
MAX_DRAWN = 150
#: (state, position) pairs a path search may visit
MAX_SEARCH = 2_000_000

Step = tuple[int, str, int]


def path_through(lts: LTS, labels: list[str], *, observable: bool,
                 status: str | None = None) -> tuple[list[Step] | None, str]:
    """A path of ``lts`` from its initial state along ``labels``, and a note.

    With ``observable``, ``tau`` steps may come anywhere between the labels (a kernel
    trace); otherwise the labels are every step.  The path ends in a state of
    ``status`` (``ok``, ``abort``, ``running``) where one can, else anywhere.
    """
    succ = lts.successors()
    names = lts.labels
    tau = lts.label_id(TAU)
    want = [lts.label_id(x) for x in labels]
    start = (lts.initial, 0)
    back: dict[tuple[int, int], tuple[tuple[int, int], int] | None] = {start: None}
    queue = deque([start])
    ends: list[tuple[int, int]] = []
    while queue:
        s, k = node = queue.popleft()
        if k == len(want):
            ends.append(node)
            if status is None or STATUS_NAMES[int(lts.status[s])] == status:
                break
        for a, t in succ[s]:
            if k < len(want) and a == want[k]:
                nxt = (t, k + 1)
            elif observable and a == tau:
                nxt = (t, k)
            else:
                continue
            if nxt not in back:
                if len(back) >= MAX_SEARCH:
                    return None, f"the path search stopped after {MAX_SEARCH:,} steps"
                back[nxt] = (node, a)
                queue.append(nxt)
    if not ends:
        reached = max(k for _, k in back)
        where = labels[reached] if reached < len(labels) else "the end"
        return None, (f"the trace is not a path of this LTS: step {reached} ({where}) is "
                      "not possible")
    good = [e for e in ends if status is None or STATUS_NAMES[int(lts.status[e[0]])] == status]
    end = good[0] if good else ends[0]
    steps: list[Step] = []
    cur: tuple[int, int] | None = end
    while cur is not None and back[cur] is not None:
        prev, a = back[cur]  # type: ignore[misc]
        steps.append((prev[0], names[a], cur[0]))
        cur = prev
    steps.reverse()
    note = "" if good else f"no path ends in a state that is {status}"
    return steps, note


def _shown(exp: Exploration, max_drawn: int) -> tuple[LTS | None, np.ndarray, str]:
    lts = exp.lts
    n = lts.num_states
    ident = np.arange(n, dtype=np.int64)
    if n <= max_drawn:
        return lts, ident, ""
    if not exp.complete:
        return None, ident, (f"the exploration stopped at {n:,} states ({exp.reason}); "
                             f"more than the {max_drawn} this page draws")
    sizes = []
    for equivalence in ("strong", "branching"):
        blocks = partition(lts, equivalence)
        q = quotient(lts, blocks, drop_inert_tau=equivalence == "branching")
        sizes.append(f"{q.num_states:,} {equivalence}")
        if q.num_states <= max_drawn:
            return q, np.asarray(blocks, dtype=np.int64), (
                f"the LTS has {n:,} states, more than the {max_drawn} drawn: this is it "
                f"minimised modulo {equivalence} bisimilarity ({q.num_states} classes)")
    return None, ident, (f"the LTS has {n:,} states ({lts.num_transitions:,} transitions); "
                         f"minimised it still has {' and '.join(sizes)} classes, more than "
                         f"the {max_drawn} this page draws (--max-drawn N draws more; "
                         "rs lts --aut writes it for other tools)")


def lts_data(exp: Exploration, title: str, *, max_drawn: int = MAX_DRAWN,
             path: list[Step] | None = None, cycle_from: int = -1,
             notes: list[str] | None = None) -> dict[str, Any]:
    """The page's data: the LTS (or its minimised form, or a message) and ``path``
    (steps of ``exp.lts``) drawn on it; steps from ``cycle_from`` on are a cycle."""
    shown, blocks, why = _shown(exp, max_drawn)
    full = exp.lts
    facts = [f"{full.num_states:,} states", f"{full.num_transitions:,} transitions",
             "complete" if exp.complete else "incomplete"]
    out_notes = list(notes or [])
    if why:
        out_notes.append(why)
    data: dict[str, Any] = {"page": "lts", "title": title, "facts": facts, "notes": out_notes,
                            "header": {}, "lts": None, "path": [], "message": why}
    if shown is None:
        return data
    minimised = shown is not full
    edges: dict[tuple[int, int], dict[str, Any]] = {}
    for s, label, d in shown.transitions():
        e = edges.setdefault((s, d), {"s": s, "d": d, "labels": [], "tau": True})
        if label not in e["labels"]:
            e["labels"].append(label)
        e["tau"] = e["tau"] and label == TAU
    edge_list = list(edges.values())
    index = {(e["s"], e["d"]): k for k, e in enumerate(edge_list)}
    pos, width, height = layered(shown.num_states, shown.initial,
                                 [(e["s"], e["d"]) for e in edge_list])
    states = []
    for k in range(shown.num_states):
        desc = exp.describe(k) if not minimised and exp.states else ""
        states.append({"x": pos[k][0], "y": pos[k][1], "status": shown.status_name(k),
                       "desc": desc[:300]})
    steps = []
    for j, (s, label, d) in enumerate(path or []):
        bs, bd = int(blocks[s]), int(blocks[d])
        edge = index.get((bs, bd))
        if edge is None or label not in edge_list[edge]["labels"]:
            continue  # an inert tau step inside one class of a branching quotient
        steps.append({"s": bs, "label": label, "d": bd, "e": edge,
                      "cycle": cycle_from >= 0 and j >= cycle_from})
    data["lts"] = {"initial": shown.initial, "states": states, "edges": edge_list,
                   "width": width, "height": height, "minimised": minimised}
    data["path"] = steps
    return data
