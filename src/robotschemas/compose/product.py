"""The product of two open systems of one composition, built breadth first in numpy.

Two parts ``x`` and ``y`` of one assemblage or network (each a set of its components,
already composed and minimised) run side by side; the connection groups that have
members in both synchronise:

* a move of one part that no group joins to the other part is a move of the product
  (an internal step, a visible transfer of a nested network, a move of the environment
  on an exposed port, or an end of a transfer that waits for a component in neither
  part);
* a group with members in both: the source's ``q!v`` (the product's environment reads
  the source slot) and every target's ``p?v`` (it writes the empty target slot) happen
  in one step.  When the two parts hold every member of the group this is the
  transfer, ``tau`` in an assemblage and ``c.v`` in a network, an *urgent* step;
  otherwise it is one move of the product that still waits for the rest;
* ``tick`` (timed): both parts let time pass and no transfer is enabled (maximal
  progress; every urgent step inside a part already keeps that part from ticking).

A product state is ended when both parts are; it is ok when both are ok.  What an ended
*composition* may still do is decided once all its parts are in
(:func:`robotschemas.compose.plan.finish`).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ..equivalence._common import csr, gather_ranges, unique_triples
from ..semantics.lts import ABORT, LTS, OK, RUNNING
from .open_lts import FRONTIER, TICK_ACTION, Action, Open, ValueSet

__all__ = ["Wiring", "product"]

IntArray = npt.NDArray[np.int64]


@dataclass(frozen=True)
class Wiring:
    """The connection groups of one composition: who takes part in each (component
    indices), the name of its transfers (a network's visible label is ``name.v``) and
    whether transfers are hidden (an assemblage)."""

    participants: Mapping[int, frozenset[int]]
    names: Mapping[int, str]
    hide: bool


class _Labels:
    """The product's label table."""

    def __init__(self) -> None:
        self.index: dict[str, int] = {}
        self.actions: list[Action] = []

    def __call__(self, a: Action) -> int:
        i = self.index.get(a.text)
        if i is None:
            i = self.index[a.text] = len(self.actions)
            self.actions.append(a)
        return i


@dataclass(frozen=True)
class _Side:
    """One part's transitions, sorted into what the product does with them (each kind
    grouped by source state: ``off[s]:off[s+1]``)."""

    solo_off: IntArray
    solo_lab: IntArray
    solo_dst: IntArray
    joint_off: IntArray
    joint_key: IntArray
    joint_dst: IntArray
    tick_off: IntArray
    tick_dst: IntArray


def _grouped(src: IntArray, n: int, *cols: IntArray) -> tuple[IntArray, ...]:
    order, off = csr(src, n)
    return (off, *(c[order] for c in cols))


def _side(o: Open, other: frozenset[int], wiring: Wiring, labels: _Labels,
          keys: dict[tuple[int, str], int]) -> _Side:
    lts = o.lts
    nlab = len(o.actions)
    solo = np.full(nlab, -1, dtype=np.int64)
    joint_pairs: list[tuple[int, int]] = []  # (label, key)
    tick = -1
    for i, a in enumerate(o.actions):
        if a.kind == "tick":
            tick = i
            continue
        if a.kind != "sync":
            solo[i] = labels(a)
            continue
        alone = frozenset(g for g in a.groups if not wiring.participants[g] & other)
        if alone:
            solo[i] = labels(Action("sync", "", a.value, alone))
        for g in sorted(a.groups - alone):
            key = keys.setdefault((g, a.value), len(keys))
            joint_pairs.append((i, key))
    n = lts.num_states
    s_lab = solo[lts.lab]
    m = s_lab >= 0
    solo_off, solo_lab, solo_dst = _grouped(lts.src[m], n, s_lab[m], lts.dst[m])
    j_src: list[IntArray] = []
    j_key: list[IntArray] = []
    j_dst: list[IntArray] = []
    for i, key in joint_pairs:
        m = lts.lab == i
        j_src.append(lts.src[m])
        j_key.append(np.full(int(m.sum()), key, dtype=np.int64))
        j_dst.append(lts.dst[m])
    empty = np.zeros(0, dtype=np.int64)
    joint_off, joint_key, joint_dst = _grouped(
        np.concatenate(j_src) if j_src else empty, n,
        np.concatenate(j_key) if j_key else empty, np.concatenate(j_dst) if j_dst else empty)
    m = lts.lab == tick
    tick_off, tick_dst = _grouped(lts.src[m], n, lts.dst[m])
    return _Side(solo_off, solo_lab, solo_dst, joint_off, joint_key, joint_dst, tick_off,
                 tick_dst)


def _gather(off: IntArray, states: IntArray) -> tuple[IntArray, IntArray]:
    return gather_ranges(off[states], off[states + 1] - off[states])


def _pairs(a_group: IntArray, b_group: IntArray) -> tuple[IntArray, IntArray, IntArray]:
    """Every pair (i, j) with ``a_group[i] == b_group[j]``: returns (group, i, j)."""
    if a_group.size == 0 or b_group.size == 0:
        empty = np.zeros(0, dtype=np.int64)
        return empty, empty, empty
    ao = np.argsort(a_group, kind="stable")
    bo = np.argsort(b_group, kind="stable")
    ua, a_start, a_count = np.unique(a_group[ao], return_index=True, return_counts=True)
    ub, b_start, b_count = np.unique(b_group[bo], return_index=True, return_counts=True)
    common, ia, ib = np.intersect1d(ua, ub, assume_unique=True, return_indices=True)
    ca, cb = a_count[ia], b_count[ib]
    total = ca * cb
    which = np.repeat(np.arange(common.shape[0], dtype=np.int64), total)
    k = np.arange(int(total.sum()), dtype=np.int64) - np.repeat(np.cumsum(total) - total,
                                                                total)
    i = ao[a_start[ia][which] + k // cb[which]]
    j = bo[b_start[ib][which] + k % cb[which]]
    return common[which], i, j


def product(x: Open, x_members: frozenset[int], y: Open, y_members: frozenset[int],
            wiring: Wiring, *, timed: bool, max_states: int) -> Open:
    """The reachable product of ``x`` and ``y`` (module doc), at most about
    ``max_states`` states: a bound reached leaves the last breadth-first level
    unexpanded, marked with :data:`~.open_lts.FRONTIER` self-loops, and the LTS
    incomplete."""
    labels = _Labels()
    keys: dict[tuple[int, str], int] = {}
    sx = _side(x, y_members, wiring, labels, keys)
    sy = _side(y, x_members, wiring, labels, keys)
    both = x_members | y_members
    nkeys = max(1, len(keys))
    key_label = np.zeros(nkeys, dtype=np.int64)
    key_urgent = np.zeros(nkeys, dtype=np.bool_)
    for (g, value), k in keys.items():
        if wiring.participants[g] <= both:
            name = "tau" if wiring.hide else f"{wiring.names[g]}.{value}"
            key_label[k] = labels(Action("tau") if wiring.hide else Action("vis", name))
            key_urgent[k] = True
        else:
            key_label[k] = labels(Action("sync", "", value, frozenset({g})))
    tick_label = labels(TICK_ACTION) if timed else -1
    mark_label = -1
    ny = np.int64(y.num_states)
    init = np.unique((x.initials[:, None] * ny + y.initials[None, :]).ravel())
    seen = init.copy()  # sorted codes x * ny + y of the states found so far
    seen_id = np.arange(init.shape[0], dtype=np.int64)
    codes_by_id = [init]
    frontier = seen_id.copy()
    f_code = init
    t_src: list[IntArray] = []
    t_lab: list[IntArray] = []
    t_dst: list[IntArray] = []  # codes, mapped to ids at the end
    count = int(init.shape[0])
    complete = x.lts.complete and y.lts.complete
    while frontier.size:
        if count > max_states:
            complete = False
            if mark_label < 0:
                mark_label = labels(Action("mark", FRONTIER))
            t_src.append(frontier)
            t_lab.append(np.full(frontier.shape[0], mark_label, dtype=np.int64))
            t_dst.append(f_code)
            break
        l_src: list[IntArray] = []
        l_lab: list[IntArray] = []
        l_dst: list[IntArray] = []
        fx, fy = f_code // ny, f_code % ny
        pos, seg = _gather(sx.solo_off, fx)
        l_src.append(frontier[seg])
        l_lab.append(sx.solo_lab[pos])
        l_dst.append(sx.solo_dst[pos] * ny + fy[seg])
        pos, seg = _gather(sy.solo_off, fy)
        l_src.append(frontier[seg])
        l_lab.append(sy.solo_lab[pos])
        l_dst.append(fx[seg] * ny + sy.solo_dst[pos])
        px, segx = _gather(sx.joint_off, fx)
        py, segy = _gather(sy.joint_off, fy)
        code, i, j = _pairs(segx * nkeys + sx.joint_key[px], segy * nkeys + sy.joint_key[py])
        seg = code // nkeys
        key = code % nkeys
        l_src.append(frontier[seg])
        l_lab.append(key_label[key])
        l_dst.append(sx.joint_dst[px[i]] * ny + sy.joint_dst[py[j]])
        if timed:
            urgent = np.zeros(frontier.shape[0], dtype=np.bool_)
            urgent[seg[key_urgent[key]]] = True
            px, segx = _gather(sx.tick_off, fx)
            py, segy = _gather(sy.tick_off, fy)
            segx_ok, segy_ok = ~urgent[segx], ~urgent[segy]
            px, segx, py, segy = px[segx_ok], segx[segx_ok], py[segy_ok], segy[segy_ok]
            seg, i, j = _pairs(segx, segy)
            l_src.append(frontier[seg])
            l_lab.append(np.full(seg.shape[0], tick_label, dtype=np.int64))
            l_dst.append(sx.tick_dst[px[i]] * ny + sy.tick_dst[py[j]])
        t_src.extend(l_src)
        t_lab.extend(l_lab)
        t_dst.extend(l_dst)
        found = np.unique(np.concatenate(l_dst))
        at = np.searchsorted(seen, found)
        old = (at < seen.shape[0]) & (seen[np.minimum(at, seen.shape[0] - 1)] == found)
        new = found[~old]
        new_ids = np.arange(count, count + new.shape[0], dtype=np.int64)
        where = np.searchsorted(seen, new)
        seen = np.insert(seen, where, new)
        seen_id = np.insert(seen_id, where, new_ids)
        codes_by_id.append(new)
        count += int(new.shape[0])
        frontier, f_code = new_ids, new
    codes = np.concatenate(codes_by_id)
    dst_codes = np.concatenate(t_dst) if t_dst else np.zeros(0, dtype=np.int64)
    dst = seen_id[np.searchsorted(seen, dst_codes)]
    px_all, py_all = codes // ny, codes % ny
    stx, sty = x.lts.status[px_all], y.lts.status[py_all]
    ended = (stx != RUNNING) & (sty != RUNNING)
    status = np.where(ended, np.where((stx == OK) & (sty == OK), OK, ABORT), RUNNING)
    actions = tuple(labels.actions)
    src = np.concatenate(t_src) if t_src else np.zeros(0, dtype=np.int64)
    lab = np.concatenate(t_lab) if t_lab else np.zeros(0, dtype=np.int64)
    loop = src == dst  # both parts' self-loops with one label give one loop twice
    if loop.any():
        trip = unique_triples(src[loop], lab[loop], dst[loop], count, len(actions))
        src = np.concatenate([src[~loop], trip[:, 0]])
        lab = np.concatenate([lab[~loop], trip[:, 1]])
        dst = np.concatenate([dst[~loop], trip[:, 2]])
    lts = LTS(labels=tuple(a.text for a in actions), initial=0,
              status=status.astype(np.int8), src=src.astype(np.int64),
              lab=lab.astype(np.int64), dst=dst.astype(np.int64), complete=complete)
    outputs: dict[str, ValueSet] = {}
    for part in (x.outputs, y.outputs):
        for port, values in part.items():
            outputs.setdefault(port, {}).update(values)
    dx, dy = x.describe, y.describe

    def describe(s: int) -> str:
        return f"{dx(int(px_all[s]))} || {dy(int(py_all[s]))}"

    return Open(lts, actions, np.arange(init.shape[0], dtype=np.int64), x.many or y.many,
                outputs, describe)
