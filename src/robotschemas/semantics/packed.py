"""Packed states: the explorer's LTS states as single integers, and their successors.

:func:`~robotschemas.semantics.explore.successors` gives states as nested tuples
(``(process state, external slots)``); storing and hashing those costs several hundred
bytes and a walk of the whole tree per transition.  Here a state is one ``int`` made of
fixed-width *fields*, each holding a small code:

* bit 0 is the *layout*.  ``1``: the process is the initial concurrent composition
  (a network, assemblage, ``##`` or ``#``) still running, and the fields are the
  external slots, the composition's own slots and one field per component (the code
  of that component's state).  ``0``: any other process, the fields are the external
  slots and the code of the whole process state.
* a slot's code is 0 when it is empty, else the code of its value; a state's code is
  its index in a table of the distinct states seen (interning).

In the first layout the successors are computed per *actor* (a component, a
connection group, the environment at one external port): an actor reads only its own
fields (``key & mask``), so its moves are cached per masked key as ``(label, delta)``
and a successor is ``key + delta``.  A component's moves are computed once for each
state of it and values on its ports, however the other components stand (SPIN's
process vector, with the transitions of one process cached).  A move that ends a
component, and time (``tick``), go through the nodes on the decoded state.

The successors are those of :func:`~robotschemas.semantics.explore.successors`, in the
same order (``tests/properties/test_packed.py`` compares the two on generated plans).

Examples
--------
>>> from robotschemas.loader import explore_term
>>> plan = "(IN[a]<v> :; OUT[b, v], IN[b]<w> :; OUT[c, w])"
>>> r = explore_term("port a, b, c", plan, timed=False)
>>> r.lts.num_states, r.describe(0)
(729, '((IN[a]) : ..., (IN[b]) : ...)')
>>> plain = explore_term("port a, b, c", plan, timed=False, packed=False)
>>> plain.lts.num_transitions == r.lts.num_transitions, plain.describe(9) == r.describe(9)
(True, True)
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

from ..errors import RSRuntimeError
from ..expressions import Value, format_value
from .concurrent import ConcNode
from .core import ENDED, LAZY, TAU, Ctx, State
from .lts import RUNNING
from .sequential import ZeroTimeLoop
from .successors import DEEP, RootState, Successors, Unexpandable, root_status

__all__ = ["Overflow", "PackedSpace", "packed_space"]

#: bits of a slot field (value codes) and of a component field but the last
VALUE_BITS, COMP_BITS = 16, 24
PackedMove = tuple[int, int]  # (label number, target key)


class Overflow(Exception):  # a signal to the explorer, not an error
    """More distinct values or component states than a field holds: explore unpacked."""


class _Table:
    """Interning: a code for every distinct object (``first`` is the first code)."""

    __slots__ = ("code", "items", "limit")

    def __init__(self, first: int, limit: int | None) -> None:
        self.code: dict[Any, int] = {}
        self.items: list[Any] = [None] * first
        self.limit = limit

    def __call__(self, x: Any) -> int:
        c = self.code.get(x)
        if c is None:
            c = self.code[x] = len(self.items)
            if self.limit is not None and c >= self.limit:
                raise Overflow
            self.items.append(x)
        return c


@dataclass(frozen=True)
class PackedSpace:
    """The LTS of :class:`~robotschemas.semantics.explore.Successors` over packed keys.

    ``moves(key)`` lists ``(label number, target key)`` (it raises what ``moves`` of the
    unpacked space raises); ``labels`` lists the label texts by number (it grows);
    ``decode`` and ``encode`` convert between keys and unpacked states; ``status(key)``
    is RUNNING, OK or ABORT.
    """

    initial: int
    moves: Callable[[int], list[PackedMove]]
    labels: list[str]
    decode: Callable[[int], RootState]
    encode: Callable[[RootState], int]
    status: Callable[[int], int]


def packed_space(space: Successors, timed: bool) -> PackedSpace:
    """Pack ``space`` (the unpacked successors).  The first layout is used only when
    the components' moves depend on nothing but their own state and ports
    (``space.local``: no EXISTS, no live-instance bound) and the composition is no
    Definition 7 scope."""
    domains, nin = space.domains, len(space.domains)
    ports = space.ports
    nports = len(ports)
    values = _Table(1, 1 << VALUE_BITS)
    vmask = (1 << VALUE_BITS) - 1
    ext_shift = [1 + VALUE_BITS * j for j in range(nports)]
    rest = 1 + VALUE_BITS * nports  # where the other fields begin
    whole = _Table(0, None)
    label_no: dict[str, int] = {}
    labels: list[str] = []

    def label(text: str) -> int:
        n = label_no.get(text)
        if n is None:
            n = label_no[text] = len(labels)
            labels.append(text)
        return n

    slot_codes: dict[tuple[Value | None, ...], int] = {}

    def pack_slots(slots: tuple[Value | None, ...]) -> int:
        k = slot_codes.get(slots)
        if k is None:
            k = 0
            for j, v in enumerate(slots):
                if v is not None:
                    k |= values(v) << ext_shift[j]
            slot_codes[slots] = k
        return k

    def ext_slots(key: int) -> tuple[Value | None, ...]:
        items = values.items
        return tuple([items[(key >> s) & vmask] for s in ext_shift])

    root_ts = space.initial[0]
    root = root_ts[0]
    conc = (space.local and isinstance(root, ConcNode) and not root.scope_exists
            and not root.has_refs)

    def encode_whole(rs: RootState) -> int:
        return (whole(rs[0]) << rest) | pack_slots(rs[1])

    def decode_whole(key: int) -> RootState:
        return whole.items[key >> rest], ext_slots(key)

    generic = space.moves

    def moves_whole(key: int) -> list[PackedMove]:
        return [(label(lab), encode(t)) for lab, t in generic(decode_whole(key))]

    def status(key: int) -> int:
        if key & 1:
            return RUNNING
        return root_status(decode_whole(key))

    encode: Callable[[RootState], int] = encode_whole
    decode: Callable[[int], RootState] = decode_whole
    moves: Callable[[int], list[PackedMove]] = moves_whole
    if conc:
        assert isinstance(root, ConcNode)
        encode, decode, moves = _composition(root, space, values, label, pack_slots,
                                             ext_slots, encode_whole, decode_whole,
                                             moves_whole,
                                             domains, nin, timed, rest)
    return PackedSpace(encode(space.initial), moves, labels, decode, encode, status)


def _composition(root: ConcNode, space: Successors, values: _Table,
                 label: Callable[[str], int],
                 pack_slots: Callable[[tuple[Value | None, ...]], int],
                 ext_slots: Callable[[int], tuple[Value | None, ...]],
                 encode_whole: Callable[[RootState], int],
                 decode_whole: Callable[[int], RootState],
                 moves_whole: Callable[[int], list[PackedMove]],
                 domains: Sequence[tuple[Value, ...]], nin: int, timed: bool, rest: int
                 ) -> tuple[Callable[[RootState], int], Callable[[int], RootState],
                            Callable[[int], list[PackedMove]]]:
    """Encoder, decoder and successors of the first layout (module doc), for states
    of ``root``; other states fall back to the second layout."""
    ctx: Ctx = space.ctx
    ports = space.ports
    port_index = {p: j for j, p in enumerate(ports)}
    vmask = (1 << VALUE_BITS) - 1
    nports, ncomps, nslots = len(ports), len(root.comps), root.num_slots
    ext_shift = [1 + VALUE_BITS * j for j in range(nports)]
    own_shift = [rest + VALUE_BITS * k for k in range(nslots)]
    comp_base = rest + VALUE_BITS * nslots
    comp_shift = [comp_base + COMP_BITS * i for i in range(ncomps)]
    cmask = (1 << COMP_BITS) - 1
    tables = [_Table(0, 1 << COMP_BITS if i < ncomps - 1 else None) for i in range(ncomps)]
    items = values.items

    def field(shift: int, width: int = VALUE_BITS) -> int:
        return ((1 << width) - 1) << shift

    def comp_code(key: int, i: int) -> int:
        if i == ncomps - 1:
            return key >> comp_shift[i]
        return (key >> comp_shift[i]) & cmask

    def encode(rs: RootState) -> int:
        ts, slots = rs
        if ts[0] is not root:
            return encode_whole(rs)
        key = 1 | pack_slots(slots)
        for k, v in enumerate(ts[2]):
            if v is not None:
                key |= values(v) << own_shift[k]
        for i, cs in enumerate(ts[1]):
            key |= tables[i](cs) << comp_shift[i]
        return key

    def decode_ts(key: int) -> State:
        comps = tuple([tables[i].items[comp_code(key, i)] for i in range(ncomps)])
        own = tuple([items[(key >> s) & vmask] for s in own_shift])
        return (root, comps, own)

    def decode(key: int) -> RootState:
        if not key & 1:
            return decode_whole(key)
        return decode_ts(key), ext_slots(key)

    # ---------------------------------------------------------------- actors
    # a component's ports: (is own slot, slot index, shift of its field)
    where = [[(own, ref if own else port_index[ref],
               own_shift[ref] if own else ext_shift[port_index[ref]])
              for _, own, ref in pm] for pm in root.port_maps]
    masks = []
    for i in range(ncomps):
        m = field(comp_shift[i], COMP_BITS) if i < ncomps - 1 else -(1 << comp_shift[i])
        for _, _, s in where[i]:
            m |= field(s)
        masks.append(m)
    caches: list[dict[int, tuple[tuple[int, int, int, int], ...]]] = [
        {} for _ in range(ncomps)]

    def slot_delta(sub: int, shift: int, v: Value | None) -> int:
        return ((0 if v is None else values(v)) - ((sub >> shift) & vmask)) << shift

    specials: list[tuple[int, State, tuple[tuple[int, Value | None], ...]]] = []

    def comp_moves(i: int, sub: int) -> tuple[tuple[int, int, int, int], ...]:
        """Component ``i``'s moves where its fields are ``sub``: ``(label, delta,
        urgency, special)``; ``special`` >= 0 numbers a move that ends the component
        (its target is settled by :func:`special`, ``delta`` is then that of the
        external slots alone)."""
        code = comp_code(sub, i)
        cs = tables[i].items[code]
        if cs[0] is ENDED:
            return ()
        vals = tuple([items[(sub >> s) & vmask] for _, _, s in where[i]])
        out: list[tuple[int, int, int, int]] = []
        for lab, ns, own_changes, up, urg in root._component_moves(i, cs, vals, ctx):
            delta = 0
            for p, v in up:
                delta += slot_delta(sub, ext_shift[port_index[p]], v)
            if ns[0] is ENDED:
                out.append((label(lab), delta, urg, len(specials)))
                specials.append((i, ns, own_changes))
                continue
            delta += (tables[i](ns) - code) << comp_shift[i]
            for k, v in own_changes:
                delta += slot_delta(sub, own_shift[k], v)
            out.append((label(lab), delta, urg, -1))
        return tuple(out)

    extmask = (1 << rest) - 2  # the external slots' fields
    settled: dict[tuple[int, int], int] = {}

    def special(key: int, n: int) -> int:
        """The key, but its external slots, after special move ``n`` from ``key``: the
        composition reacts to the end of a component (it depends on nothing else)."""
        high = key >> rest
        found = settled.get((high, n))
        if found is None:
            i, ns, own_changes = specials[n]
            ts = decode_ts(key)
            comps, slots = ts[1], ts[2]
            were = frozenset(k for k, c in enumerate(comps) if c[0] is ENDED)
            if own_changes:
                ls = list(slots)
                for k, v in own_changes:
                    ls[k] = v
                slots = tuple(ls)
            new = root._settle((*comps[:i], ns, *comps[i + 1:]), slots, were, ctx)
            found = settled[(high, n)] = encode((new, empty))
        return found

    empty: tuple[Value | None, ...] = (None,) * nports
    ticked: dict[int, list[int]] = {}

    def tick(key: int) -> list[int]:
        """The keys, but their external slots, after a tick from ``key``."""
        high = key >> rest
        found = ticked.get(high)
        if found is None:
            found = ticked[high] = [encode((ns, empty)) for ns in
                                    root.tick(decode_ts(key), ctx)]
        return found

    group_masks = [field(own_shift[src]) | sum(field(own_shift[t]) for t in targets)
                   for _, src, targets in root.groups]
    group_caches: list[dict[int, tuple[int, int] | None]] = [{} for _ in root.groups]

    def group_move(g: int, sub: int) -> tuple[int, int] | None:
        name, src, targets = root.groups[g]
        code = (sub >> own_shift[src]) & vmask
        if code == 0 or any((sub >> own_shift[t]) & vmask for t in targets):
            return None
        delta = -code << own_shift[src]
        for t in targets:
            delta += code << own_shift[t]
        text = TAU if root.hide else f"{name}.{format_value(items[code])}"
        return label(text), delta

    writes = [tuple((label(f"{ports[j]}?{format_value(v)}"), values(v) << ext_shift[j])
                    for v in domains[j]) for j in range(nin)]
    reads: list[dict[int, tuple[int, int]]] = [{} for _ in range(nports)]
    tick_label = label("tick")

    def moves(key: int) -> list[PackedMove]:
        if not key & 1:
            return moves_whole(key)
        out: list[PackedMove] = []
        push = out.append
        urgent = False
        try:
            for i in range(ncomps):
                sub = key & masks[i]
                cache = caches[i]
                ms = cache.get(sub)
                if ms is None:
                    ms = comp_moves(i, sub)
                    cs = tables[i].items[comp_code(sub, i)]
                    if cs[0] is ENDED or not cs[0].has_refs:
                        cache[sub] = ms
                for lab, delta, urg, n in ms:
                    if urg != LAZY:
                        urgent = True
                    if n < 0:
                        push((lab, key + delta))
                    else:
                        push((lab, special(key, n) | ((key & extmask) + delta)))
        except ZeroTimeLoop as e:
            raise RSRuntimeError(e.message) from None
        except RecursionError:
            raise Unexpandable(DEEP) from None
        for g in range(len(group_masks)):
            sub = key & group_masks[g]
            gc = group_caches[g]
            if sub in gc:
                gm = gc[sub]
            else:
                gm = gc[sub] = group_move(g, sub)
            if gm is not None:
                urgent = True
                push((gm[0], key + gm[1]))
        for j in range(nin):
            if not (key >> ext_shift[j]) & vmask:
                for lab, delta in writes[j]:
                    push((lab, key + delta))
        for j in range(nin, nports):
            code = (key >> ext_shift[j]) & vmask
            if code:
                rm = reads[j].get(code)
                if rm is None:
                    rm = reads[j][code] = (label(f"{ports[j]}!{format_value(items[code])}"),
                                           -code << ext_shift[j])
                push((rm[0], key + rm[1]))
        if timed and not urgent:
            try:
                nexts = tick(key)
            except ZeroTimeLoop as e:
                raise RSRuntimeError(e.message) from None
            except RecursionError:
                raise Unexpandable(DEEP) from None
            ext = key & extmask
            for high in nexts:
                push((tick_label, high | ext))
        return out

    return encode, decode, moves
