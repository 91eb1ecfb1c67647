"""Branching bisimulation in O(m (log n + log |Act|)): Groote–Wijs partition refinement.

The algorithm of Groote & Wijs (TACAS 2016, "An O(m log n) algorithm for stuttering
equivalence and branching bisimulation") on the Kripke structure of :mod:`._kripke`,
with its own treatment of new bottom states (isolated in a block of their own, in the
spirit of the four-way split of Groote & Jansen, CONCUR 2025).  Pure Python over lists.

Steps:

1. :func:`.branching.collapse_tau_cycles` (O(n + m)): the inert candidates (``tau``
   between equal-status states) become acyclic.
2. :func:`._kripke.kripke`: ``N <= n + m`` nodes, ``M <= 2m`` unlabelled edges; divergence-
   blind stuttering equivalence there, restricted to the states, is the answer.
3. Refinement.  *Blocks* (Valmari–Lehtinen slices of one array, bottom states first)
   refine *constellations* (unions of blocks).  An edge inside a block is *inert*; a
   *bottom* state has no inert edge.  Invariant: for a block ``R`` and constellation
   ``E`` not containing ``R``, if some state of ``R`` has an edge into ``E`` then every
   bottom state of ``R`` has one.  Edges sit in *slices* (one per source block and target
   constellation, contiguous in one array); a *cell* per (state, target constellation)
   counts that state's edges into it, and the cells of bottom states are listed per
   slice, so ``hits(slice)`` = how many bottom states of its block have an edge in it.

   Round: take a constellation ``C`` with two or more blocks, split off the smaller
   ``B`` of two of them (``|B| <= |C|/2``) as a new constellation; walk the edges into
   ``B`` (moving them into new slices and cells, marking their sources).  Then split:
   ``B`` under ``C \\ B`` (direct states found by walking ``B``'s out-edges); every
   marked block ``R`` under ``B`` (direct = marked); and, if ``R`` lies outside ``C``,
   its part that reaches ``B`` under ``C \\ B`` (the edges of that part's slice into
   ``C`` give the direct states; its bottom states without such an edge are the bottom
   states not listed in the slice).

   *Split* of ``R`` under a set ``D`` of direct states: ``pos`` = states that reach ``D``
   by inert edges, ``neg`` = the rest.  Two searches run in lockstep, one backward from
   ``D`` over inert edges, one backward from the bottom states outside ``D`` (a state
   joins once all its inert successors have, unless it is direct), each charged
   ``1 + outdeg(v) + inert indegree(v)`` per state ``v``; the first to finish names the
   smaller part, which is moved.  ``neg`` gets no new bottom states.  The states ``X``
   of ``pos`` with an edge into ``neg`` (formerly inert) include every new bottom state;
   ``pos`` is split again under ``X``: the part that cannot reach ``X`` keeps only old
   bottom states, the part that can (a *new-bottom block*) has only new ones.  (Sound:
   an old bottom state of ``R`` has no edge into ``neg``; the others do.)

   *Stabilisation*: a new-bottom block, and each block split from one, checks its
   slices (other than its own constellation's) one by one: ``hits == #bottom states``
   means stable for that slice (moved behind the unchecked ones), else it is split under
   that slice and checking goes on in the parts.

Complexity (``N``, ``M`` of the Kripke structure; ``log N = O(log n + log |Act|)``):

* a node is in a split-off ``B`` at most ``log2 N`` times: walking ``B``'s in- and
  out-edges and moving their cells and slices is O(M log N) over the run;
* a split costs O(weight of its smaller part) (lockstep, then moving its states,
  out-edges, cells and inert edges); a part weighs at most half its block plus one and
  weights never grow, so each state and edge is charged O(log(N + M)) times;
* seeds: marked states are paid by the edges into ``B``; bottom states with an edge
  into the splitting slice are paid once per (state, constellation) cell; a non-bottom
  state tested for "has an edge into E" whose inert successors are all in ``neg`` is
  either in ``neg`` (paid by its weight) or becomes a bottom state, which happens once;
* becoming bottom (listing the cells) is once per state; a slice check that succeeds
  is paid by a cell of a new bottom state, one that fails by a split (at most ``N``).

Total **O(M log N) = O(m (log n + log |Act|))** time, O(n + m) memory; the set-up uses
numpy sorts, O(m log m).  ``groote_wijs_with_work`` also returns a count of the
elementary steps (states and edges visited).

Examples
--------
>>> from robotschemas.semantics.lts import LTS
>>> lts = LTS.from_edges(4, [(0, "tau", 1), (1, "a", 2), (3, "a", 2)])
>>> groote_wijs(lts).tolist()
[0, 0, 1, 0]
"""

from __future__ import annotations

import numpy as np

from robotschemas.equivalence._accel import native
from robotschemas.equivalence._common import (
    BoolArray,
    IntArray,
    canonical,
    check_bool,
    check_lts,
)
from robotschemas.equivalence._kripke import kripke
from robotschemas.equivalence.branching import collapse_tau_cycles
from robotschemas.semantics.lts import LTS

__all__ = ["groote_wijs", "groote_wijs_with_work", "refine_collapsed"]


def groote_wijs(lts: LTS, *, ignore_status: bool = False) -> IntArray:
    """Branching bisimilarity classes by Groote–Wijs refinement, O(m (log n + log |Act|)).

    Parameters
    ----------
    lts : LTS
        The transition system; ``tau`` is the invisible label.
    ignore_status : bool
        Do not tell ok from abort states (running states stay apart).

    Returns
    -------
    numpy.ndarray
        Canonical block id per state.

    Examples
    --------
    >>> from robotschemas.semantics.lts import LTS
    >>> lts = LTS.from_edges(4, [(0, "tau", 1), (0, "b", 3), (1, "a", 2), (3, "a", 2)])
    >>> groote_wijs(lts).tolist()
    [0, 1, 2, 1]
    """
    return groote_wijs_with_work(lts, ignore_status=ignore_status)[0]


def groote_wijs_with_work(lts: LTS, *, ignore_status: bool = False) -> tuple[IntArray, int]:
    """:func:`groote_wijs` and the number of elementary steps of the refinement."""
    check_lts(lts)
    check_bool(ignore_status, "ignore_status")
    small, where = collapse_tau_cycles(lts, ignore_status)
    states, work = refine_collapsed(small, ignore_status)
    return canonical(states[where]), work


def refine_collapsed(
    small: LTS, ignore_status: bool, start: IntArray | None = None
) -> tuple[IntArray, int]:
    """Groote–Wijs on a ``tau``-cycle-collapsed LTS (see
    :func:`.branching.collapse_tau_cycles`), from the status classes or from ``start``.

    ``start`` (canonical block per state) must lie between the status classes and
    branching bisimilarity, as every partition that signature refinement reaches on
    its way does; the result (block per state, not canonical) and the step count are
    then those of a run that began there.
    """
    k = kripke(small, ignore_status, start)
    core = native()
    if core is not None:
        nodes = np.empty(k.n, dtype=np.int64)
        work = core.groote_wijs(np.ascontiguousarray(k.src), np.ascontiguousarray(k.dst),
                                np.ascontiguousarray(k.candidate), k.initial, nodes)
        return nodes[: small.num_states], work
    blk, work = _refine(k.n, k.src, k.dst, k.candidate, k.initial)
    return np.asarray(blk[: small.num_states], dtype=np.int64), work


def _csr(keys: IntArray, n: int) -> tuple[list[int], list[int]]:
    order = np.argsort(keys, kind="stable")
    off = np.zeros(n + 1, dtype=np.int64)
    np.cumsum(np.bincount(keys, minlength=n), out=off[1:])
    return order.tolist(), off.tolist()


def _refine(
    n: int, src_a: IntArray, dst_a: IntArray, cand_a: BoolArray, init_a: IntArray
) -> tuple[list[int], int]:
    """Stuttering equivalence classes (block id per node) and the work count."""
    m = int(src_a.shape[0])
    esrc: list[int] = src_a.tolist()
    edst: list[int] = dst_a.tolist()
    oarr, ostart = _csr(src_a, n)  # all out-edges per node
    iarr, istart = _csr(dst_a, n)  # all in-edges per node
    # inert edges: per node, its inert out-edges (and in-edges) first in its range
    cidx = np.flatnonzero(cand_a)
    io_order, io_start = _csr(src_a[cidx], n)
    ii_order, ii_start = _csr(dst_a[cidx], n)
    io_arr: list[int] = cidx[io_order].tolist()
    ii_arr: list[int] = cidx[ii_order].tolist()
    io_cnt = [io_start[s + 1] - io_start[s] for s in range(n)]
    ii_cnt = [ii_start[s + 1] - ii_start[s] for s in range(n)]
    io_pos = [0] * m
    ii_pos = [0] * m
    for j, e in enumerate(io_arr):
        io_pos[e] = j
    for j, e in enumerate(ii_arr):
        ii_pos[e] = j

    # blocks: perm[bstart:bbot] bottom states, perm[bbot:bend] the others
    k0 = int(init_a.max()) + 1
    nonbottom = np.asarray(io_cnt, dtype=np.int64) > 0
    order = np.lexsort((nonbottom, init_a))
    perm: list[int] = order.tolist()
    pos = [0] * n
    for i, s in enumerate(perm):
        pos[s] = i
    blk: list[int] = init_a.tolist()
    counts = np.bincount(init_a, minlength=k0)
    ends = np.cumsum(counts)
    bstart: list[int] = (ends - counts).tolist()
    bend: list[int] = ends.tolist()
    bbot: list[int] = (ends - counts + np.bincount(init_a[~nonbottom], minlength=k0)).tolist()
    bcons = [0] * k0
    pending = [False] * k0
    bhead = [-1] * k0  # doubly linked list of each block's slices
    btail = [-1] * k0
    # constellations: member lists with positions for O(1) removal
    cmem: list[list[int]] = [list(range(k0))]
    cpos: list[int] = list(range(k0))
    cstack: list[int] = [0] if k0 > 1 else []
    pstack: list[int] = []

    # slices: edges of one (source block, target constellation) contiguous in tarr
    by_block = np.argsort(init_a[src_a], kind="stable")
    tarr: list[int] = by_block.tolist()
    tpos = [0] * m
    for i, e in enumerate(tarr):
        tpos[e] = i
    sl_of_block: dict[int, int] = {}
    sl_start: list[int] = []
    sl_end: list[int] = []
    if m:
        ecount = np.bincount(init_a[src_a], minlength=k0)
        eend = np.cumsum(ecount)
        for b in np.flatnonzero(ecount).tolist():
            sl_of_block[b] = len(sl_start)
            sl_start.append(int(eend[b] - ecount[b]))
            sl_end.append(int(eend[b]))
    ns = len(sl_start)
    sl_block: list[int] = list(sl_of_block)
    sl_cons = [0] * ns
    sl_next = [-1] * ns
    sl_prev = [-1] * ns
    sl_checked = [False] * ns
    sl_hits = [0] * ns
    sl_bl = [-1] * ns  # head of the list of bottom-state cells in the slice
    pstamp = [0] * ns
    partner = [0] * ns
    sl_free: list[int] = []
    for b, sl in sl_of_block.items():
        bhead[b] = btail[b] = sl
    tslice = [sl_of_block[b] for b in init_a[src_a].tolist()]

    # cells: one per (node, target constellation), shared by the node's edges there
    tcell: list[int] = list(esrc)
    cnt = [ostart[s + 1] - ostart[s] for s in range(n)]
    cell_state = list(range(n))
    cell_sl = [-1] * n
    cell_next = [-1] * n
    cell_prev = [-1] * n
    cell_free: list[int] = []

    flag = [0] * n  # marks with tokens (direct states, skipped seeds)
    inpos = [0] * n  # search stamps
    rstamp = [0] * n
    rem = [0] * n
    cstamp = [0] * n
    newcell = [0] * n
    oldcell = [0] * n
    counters = [0, 0, 0, 0]  # work, token, batch, split id

    def link_cell(c: int, sl: int) -> None:
        h = sl_bl[sl]
        cell_sl[c] = sl
        cell_prev[c] = -1
        cell_next[c] = h
        if h >= 0:
            cell_prev[h] = c
        sl_bl[sl] = c
        sl_hits[sl] += 1

    def unlink_cell(c: int) -> None:
        sl = cell_sl[c]
        p, q = cell_prev[c], cell_next[c]
        if p >= 0:
            cell_next[p] = q
        else:
            sl_bl[sl] = q
        if q >= 0:
            cell_prev[q] = p
        cell_sl[c] = -1
        sl_hits[sl] -= 1

    def slice_link(sl: int, b: int, at_head: bool) -> None:
        if at_head:
            h = bhead[b]
            sl_prev[sl], sl_next[sl] = -1, h
            if h >= 0:
                sl_prev[h] = sl
            else:
                btail[b] = sl
            bhead[b] = sl
        else:
            t = btail[b]
            sl_next[sl], sl_prev[sl] = -1, t
            if t >= 0:
                sl_next[t] = sl
            else:
                bhead[b] = sl
            btail[b] = sl

    def slice_unlink(sl: int) -> None:
        b = sl_block[sl]
        p, q = sl_prev[sl], sl_next[sl]
        if p >= 0:
            sl_next[p] = q
        else:
            bhead[b] = q
        if q >= 0:
            sl_prev[q] = p
        else:
            btail[b] = p

    def new_slice(parent: int, b: int, cons: int) -> int:
        if sl_free:
            sl = sl_free.pop()
        else:
            sl = len(sl_start)
            for arr in (sl_start, sl_end, sl_block, sl_cons, sl_next, sl_prev, sl_hits):
                arr.append(0)
            sl_checked.append(False)
            sl_bl.append(-1)
            pstamp.append(0)
            partner.append(0)
        sl_start[sl] = sl_end[sl] = sl_end[parent]
        sl_block[sl], sl_cons[sl], sl_hits[sl], sl_bl[sl] = b, cons, 0, -1
        sl_checked[sl] = sl_checked[parent]
        slice_link(sl, b, not sl_checked[sl])
        return sl

    def drop_empty(slices: list[int]) -> None:
        for sl in slices:
            if sl_start[sl] == sl_end[sl]:
                slice_unlink(sl)
                sl_free.append(sl)

    def make_bottom(u: int) -> None:
        b = blk[u]
        p, q = pos[u], bbot[b]
        v = perm[q]
        perm[p], perm[q] = v, u
        pos[v], pos[u] = p, q
        bbot[b] = q + 1
        for j in range(ostart[u], ostart[u + 1]):
            e = oarr[j]
            c = tcell[e]
            if cell_sl[c] < 0:
                link_cell(c, tslice[e])
        counters[0] += ostart[u + 1] - ostart[u] + 1

    def reset_checks(b: int) -> None:
        own = bcons[b]
        sl = bhead[b]
        todo: list[int] = []
        while sl >= 0:
            todo.append(sl)
            sl = sl_next[sl]
        bhead[b] = btail[b] = -1
        for sl in todo:
            sl_checked[sl] = sl_cons[sl] == own
            slice_link(sl, b, not sl_checked[sl])
        counters[0] += len(todo)
        if not pending[b]:
            pending[b] = True
            pstack.append(b)

    def block_split(r: int, part: list[int], track: int, tracked_new: bool) -> tuple[int, int]:
        """Move the states ``part`` of block ``r`` into a new block; follow slice ``track``."""
        z = len(bstart)
        c = bcons[r]
        bcons.append(c)
        pending.append(pending[r])
        if pending[r]:
            pstack.append(z)
        bhead.append(-1)
        btail.append(-1)
        cpos.append(len(cmem[c]))
        cmem[c].append(z)
        if len(cmem[c]) == 2:
            cstack.append(c)
        end, bb = bend[r], bbot[r]
        lb = [s for s in part if pos[s] < bb]
        k = end
        for s in part:
            if pos[s] >= bb:
                k -= 1
                p, v = pos[s], perm[k]
                perm[p], perm[k] = v, s
                pos[v], pos[s] = p, k
        zs = k
        for s in lb:
            bb -= 1
            p, v = pos[s], perm[bb]
            perm[p], perm[bb] = v, s
            pos[v], pos[s] = p, bb
            zs -= 1
            v = perm[zs]
            perm[bb], perm[zs] = v, s
            pos[v], pos[s] = bb, zs
        bbot[r] = bb
        bend[r] = zs
        bstart.append(zs)
        bbot.append(zs + len(lb))
        bend.append(end)
        for s in part:
            blk[s] = z
        counters[2] += 1
        batch = counters[2]
        touched: list[int] = []
        moved = 0
        for s in part:
            for j in range(ostart[s], ostart[s + 1]):
                e = oarr[j]
                sl = tslice[e]
                if pstamp[sl] != batch:
                    pstamp[sl] = batch
                    partner[sl] = new_slice(sl, z, sl_cons[sl])
                    touched.append(sl)
                to = partner[sl]
                p = tpos[e]  # move e to the end of sl, which is where ``to`` starts
                last = sl_end[sl] - 1
                f = tarr[last]
                tarr[p], tarr[last] = f, e
                tpos[f], tpos[e] = p, last
                sl_end[sl] = sl_start[to] = last
                tslice[e] = to
                ce = tcell[e]
                if cell_sl[ce] == sl:
                    unlink_cell(ce)
                    link_cell(ce, to)
            moved += ostart[s + 1] - ostart[s] + 1
        counters[0] += moved
        if track >= 0:
            if tracked_new:
                track = partner[track] if pstamp[track] == batch else -1
            elif sl_start[track] == sl_end[track]:
                track = -1
        drop_empty(touched)
        return z, track

    def refine(
        r: int,
        seeds: list[int] | None,
        sig: int,
        tok: int,
        track: int,
        track_pos: bool,
        isolate: bool,
    ) -> tuple[int, int, int]:
        """Split block ``r`` into (reaches direct states, does not); see the docstring.

        Direct states: ``seeds`` (all flagged ``tok``), or the sources of slice ``sig``.
        Returns the block of the first part without new bottom states (or -1), that of
        the second part (or -1) and the slice ``track`` followed into the part named by
        ``track_pos``.
        """
        counters[3] += 1
        sid = counters[3]
        cons = -1
        lo = hi = 0
        if sig >= 0:
            cons = sl_cons[sig]
            c = sl_bl[sig]
            while c >= 0:
                flag[cell_state[c]] = tok
                c = cell_next[c]
            lo, hi = sl_start[sig], sl_end[sig]
        plist: list[int] = seeds if seeds is not None else []
        bs, bb = bstart[r], bbot[r]
        size = bend[r] - bs
        f1: list[int] = []
        f2: list[int] = []
        i1 = q1 = e1 = e1end = w1 = d1 = 0
        q2 = e2 = e2end = w2 = d2 = 0
        k2 = bs
        pos_done = False
        while True:
            if w1 <= w2:
                if d1:
                    t = min(d1, w2 - w1 + 1)
                    d1 -= t
                    w1 += t
                    continue
                w1 += 1
                if e1 < e1end:
                    u = esrc[ii_arr[e1]]
                    e1 += 1
                elif q1 < len(f1):
                    v = f1[q1]
                    q1 += 1
                    e1 = ii_start[v]
                    e1end = e1 + ii_cnt[v]
                    d1 = ostart[v + 1] - ostart[v]
                    continue
                elif i1 < len(plist):
                    u = plist[i1]
                    i1 += 1
                elif lo < hi:
                    u = esrc[tarr[lo]]
                    lo += 1
                else:
                    pos_done = True
                    break
                if inpos[u] != sid:
                    inpos[u] = sid
                    f1.append(u)
            else:
                if d2:
                    t = min(d2, w1 - w2 + 1)
                    d2 -= t
                    w2 += t
                    continue
                w2 += 1
                if e2 < e2end:
                    u = esrc[ii_arr[e2]]
                    e2 += 1
                    if rstamp[u] != sid:
                        rstamp[u] = sid
                        rem[u] = io_cnt[u]
                    rem[u] -= 1
                    if rem[u]:
                        continue
                    if cons < 0:
                        if flag[u] == tok:
                            continue
                    else:
                        j, jend = ostart[u], ostart[u + 1]
                        while j < jend and bcons[blk[edst[oarr[j]]]] != cons:
                            j += 1
                        w2 += j - ostart[u]
                        if j < jend:
                            continue
                    f2.append(u)
                elif q2 < len(f2):
                    v = f2[q2]
                    q2 += 1
                    e2 = ii_start[v]
                    e2end = e2 + ii_cnt[v]
                    d2 = ostart[v + 1] - ostart[v]
                elif k2 < bb:
                    u = perm[k2]
                    k2 += 1
                    if flag[u] != tok:
                        f2.append(u)
                else:
                    break
        counters[0] += w1 + w2
        part = f1 if pos_done else f2
        if not part or len(part) == size:
            if pos_done == bool(part):  # everything reaches a direct state
                return r, -1, (track if track_pos else -1)
            return -1, r, (-1 if track_pos else track)
        z, track = block_split(r, part, track, pos_done == track_pos)
        posb, negb = (z, r) if pos_done else (r, z)
        # the edges from pos into neg are no longer inert
        cross: list[int] = []
        if pos_done:
            for v in part:
                for j in range(io_start[v], io_start[v] + io_cnt[v]):
                    e = io_arr[j]
                    if blk[edst[e]] != z:
                        cross.append(e)
                counters[0] += io_cnt[v]
        else:
            for v in part:
                for j in range(ii_start[v], ii_start[v] + ii_cnt[v]):
                    e = ii_arr[j]
                    if blk[esrc[e]] != z:
                        cross.append(e)
                counters[0] += ii_cnt[v]
        counters[1] += 1
        xtok = counters[1]
        xs: list[int] = []
        for e in cross:
            u, w = esrc[e], edst[e]
            p = io_pos[e]
            last = io_start[u] + io_cnt[u] - 1
            f = io_arr[last]
            io_arr[p], io_arr[last] = f, e
            io_pos[f], io_pos[e] = p, last
            io_cnt[u] -= 1
            p = ii_pos[e]
            last = ii_start[w] + ii_cnt[w] - 1
            f = ii_arr[last]
            ii_arr[p], ii_arr[last] = f, e
            ii_pos[f], ii_pos[e] = p, last
            ii_cnt[w] -= 1
            if flag[u] != xtok:
                flag[u] = xtok
                xs.append(u)
            if io_cnt[u] == 0:
                make_bottom(u)
        counters[0] += len(cross)
        if isolate and xs:
            zpos, znot, track = refine(posb, xs, -1, xtok, track, False, False)
            if zpos >= 0:
                reset_checks(zpos)
            return znot, negb, track
        return posb, negb, track

    def new_token() -> int:
        counters[1] += 1
        return counters[1]

    # the bottom states' cells, listed per slice
    for s in range(n):
        if io_cnt[s] == 0 and cnt[s]:
            link_cell(s, tslice[oarr[ostart[s]]])
    counters[0] += n + m

    while cstack:
        big = cstack[-1]
        members = cmem[big]
        if len(members) < 2:
            cstack.pop()
            continue
        b0, b1 = members[0], members[1]
        small = b0 if bend[b0] - bstart[b0] <= bend[b1] - bstart[b1] else b1
        last = members[-1]
        members[cpos[small]] = last
        cpos[last] = cpos[small]
        members.pop()
        new_c = len(cmem)
        cmem.append([small])
        cpos[small] = 0
        bcons[small] = new_c
        # move the edges into the small block to new cells and slices; mark sources
        counters[2] += 1
        batch = counters[2]
        mtok = new_token()
        marked: dict[int, list[int]] = {}
        old_slice: dict[int, int] = {}
        sources: list[int] = []
        moved_from: list[int] = []
        for i in range(bstart[small], bend[small]):
            x = perm[i]
            for j in range(istart[x], istart[x + 1]):
                e = iarr[j]
                s = esrc[e]
                sl = tslice[e]
                if pstamp[sl] != batch:
                    pstamp[sl] = batch
                    partner[sl] = new_slice(sl, sl_block[sl], new_c)
                    moved_from.append(sl)
                to = partner[sl]
                p = tpos[e]
                last = sl_end[sl] - 1
                f = tarr[last]
                tarr[p], tarr[last] = f, e
                tpos[f], tpos[e] = p, last
                sl_end[sl] = sl_start[to] = last
                tslice[e] = to
                c = tcell[e]
                if cstamp[s] != batch:
                    cstamp[s] = batch
                    nc = cell_free.pop() if cell_free else len(cnt)
                    if nc == len(cnt):
                        for arr in (cnt, cell_state, cell_next, cell_prev):
                            arr.append(0)
                        cell_sl.append(-1)
                    cnt[nc], cell_state[nc], cell_sl[nc] = 0, s, -1
                    newcell[s], oldcell[s] = nc, c
                    sources.append(s)
                    if pos[s] < bbot[blk[s]]:
                        link_cell(nc, to)
                nc = newcell[s]
                cnt[c] -= 1
                cnt[nc] += 1
                tcell[e] = nc
                rb = blk[s]
                if rb != small and flag[s] != mtok:
                    flag[s] = mtok
                    if rb in marked:
                        marked[rb].append(s)
                    else:
                        marked[rb] = [s]
                        old_slice[rb] = sl
            counters[0] += istart[x + 1] - istart[x] + 1
        for s in sources:
            c = oldcell[s]
            if cnt[c] == 0:
                if cell_sl[c] >= 0:
                    unlink_cell(c)
                cell_free.append(c)
        for rb, sl in old_slice.items():
            if sl_start[sl] == sl_end[sl]:
                old_slice[rb] = -1
        drop_empty(moved_from)
        # the small block under the rest of its old constellation
        btok = new_token()
        direct: list[int] = []
        for i in range(bstart[small], bend[small]):
            s = perm[i]
            for j in range(ostart[s], ostart[s + 1]):
                if bcons[blk[edst[oarr[j]]]] == big:
                    flag[s] = btok
                    direct.append(s)
                    break
            counters[0] += ostart[s + 1] - ostart[s] + 1
        if direct:
            refine(small, direct, -1, btok, -1, True, True)
        # every marked block under the small block, and (if outside) under the rest
        for rb, states in marked.items():
            outside = bcons[rb] != big
            track = old_slice[rb] if outside else -1
            posb, _, track = refine(rb, states, -1, mtok, track, True, True)
            if outside and posb >= 0 and track >= 0:
                refine(posb, None, track, new_token(), -1, True, True)
        # stabilise the blocks with new bottom states
        while pstack:
            q = pstack.pop()
            while pending[q]:
                h = bhead[q]
                if h < 0 or sl_checked[h]:
                    pending[q] = False
                    break
                counters[0] += 1
                if sl_hits[h] == bbot[q] - bstart[q]:
                    sl_checked[h] = True
                    slice_unlink(h)
                    slice_link(h, q, False)
                    continue
                a, b, _ = refine(q, None, h, new_token(), -1, True, True)
                if a == q and b < 0:  # pragma: no cover - would be a bug
                    raise RuntimeError("unstable slice did not split its block")
    return blk, counters[0]
