"""Compile checked RS terms into the node graph that the explorer runs.

Static facts are settled here once: free names and bindings, which bindings each node
must keep (``needed``), interfaces and the wiring of every concurrent composition,
renaming of ports at instance boundaries, and which schemas EXISTS must see.  Bodies of
defined schemas are compiled lazily and cached per (schema, port renaming, results), so
recursion compiles to a cycle in the graph.

Examples
--------
>>> from ..syntax.parser import parse_program, parse_term
>>> from ..syntax.check import check_program
>>> model = check_program(parse_program("port a, b")).model
>>> node = Compiler(model).term(parse_term("IN[a]<v> : OUT[b, v]"))
>>> node.ins, node.outs
(('a',), ('b',))
"""

from __future__ import annotations

from collections.abc import Callable, Mapping

from ..errors import RSStaticError
from ..expressions import Value, free_names
from ..syntax import ast as A
from ..syntax.check import bound_names
from ..syntax.interface import Interface, concurrent_parts, is_concurrent, term_interface, wire
from ..syntax.model import Model
from .automaton_node import AutomatonNode
from .concurrent import ConcNode, PortMap
from .core import Node
from .leaves import (
    AbortNode,
    AbstractNode,
    DelayNode,
    ExistsNode,
    InfNode,
    InNode,
    NullNode,
    OutNode,
    RanNode,
)
from .sequential import InstanceNode, SeqNode
from .sharing import ScopeNode, SharedRef

__all__ = ["Compiler", "free_vars"]

Rename = Mapping[str, str]


def free_vars(t: A.Term) -> frozenset[str]:
    """Names a term reads from its environment (parameters and outer bindings)."""
    if isinstance(t, A.Instance):
        out: set[str] = set()
        for a in t.args:
            out |= free_names(a.value)
        return frozenset(out)
    if isinstance(t, A.Primitive):
        if t.name == "OUT" and len(t.args) == 2:
            return frozenset(free_names(t.args[1]))
        if t.name == "DELAY" and t.args:
            return frozenset(free_names(t.args[0]))
        if t.name in ("EXISTS", "LOCATE") and t.args:
            return frozenset(free_names(t.args[0]))
        return frozenset()
    if isinstance(t, A.Compose):
        left, right = free_vars(t.left), free_vars(t.right)
        if t.op in (":", "::", ":;"):
            return left | (right - bound_names(t.left))
        return left | right
    comps, _, _, _ = concurrent_parts(t)
    result: frozenset[str] = frozenset()
    for c in comps:
        result |= free_vars(c)
    return result


class Compiler:
    """Compiles terms of one program (its :class:`Model`)."""

    def __init__(self, model: Model) -> None:
        self.model = model
        self.base_env: dict[str, Value] = dict(model.enum_constants)
        self._bodies: dict[tuple[object, ...], Node] = {}
        self._iface: dict[int, Interface] = {}
        self._scopes: list[tuple[int, dict[A.Term, int]]] = []
        self._compiling: set[int] = set()
        self._key_needs: dict[int, set[str]] = {}  # shared term -> results read from it
        self._next_key = 0
        self._scope_counter = 0
        self.warnings: list[str] = []
        #: whether some state can hold ever more instances (``::``, or recursion through
        #: a concurrent composition): only then is the live-instance bound checked
        self.may_grow = False
        self._recursive = _recursive_definitions(model)
        self.uses_exists = False
        self.tracked: set[str] = set()
        dynamic = False
        for info in model.schemas.values():
            body = info.body
            if body is None:
                continue
            for s in A.subterms(body):
                if isinstance(s, A.Primitive) and s.name in ("EXISTS", "LOCATE") and s.args:
                    self.uses_exists = True
                    target = s.args[0]
                    if isinstance(target, A.Var) and target.name in model.schemas:
                        self.tracked.add(target.name)
                    else:
                        dynamic = True
        if dynamic:
            self.tracked = set(model.schemas)

    def note_term(self, t: A.Term) -> None:
        """Account for EXISTS in a term that is not part of the program (``-e``)."""
        for s in A.subterms(t):
            if isinstance(s, A.Primitive) and s.name in ("EXISTS", "LOCATE") and s.args:
                self.uses_exists = True
                target = s.args[0]
                if isinstance(target, A.Var) and target.name in self.model.schemas:
                    self.tracked.add(target.name)
                else:
                    self.tracked = set(self.model.schemas)

    def interface(self, t: A.Term) -> Interface:
        key = id(t)
        found = self._iface.get(key)
        if found is None:
            errors: list[str] = []
            found = term_interface(t, self.model, report=lambda d: errors.append(d.message))
            self._iface[key] = found
        return found

    # --------------------------------------------------------------------- terms
    def term(self, t: A.Term, rename: Rename | None = None,
             needed: frozenset[str] = frozenset()) -> Node:
        """The node of term ``t`` whose ports are renamed by ``rename``."""
        self.note_term(t)
        return self._term(t, dict(rename or {}), needed)

    def _term(self, t: A.Term, rename: dict[str, str], needed: frozenset[str],
              nested: bool = False) -> Node:
        """``nested``: ``t`` is a direct component of a concurrent composition."""
        ref = self._shared_ref(t, rename, needed)
        if ref is not None:
            return ref
        node = self._term_inner(t, rename, needed, nested)
        return node

    def _term_inner(self, t: A.Term, rename: dict[str, str], needed: frozenset[str],
                    nested: bool) -> Node:
        if isinstance(t, A.Primitive):
            return self._primitive(t, rename, needed)
        if isinstance(t, A.Instance):
            return self._instance(t, rename, needed)
        if isinstance(t, A.Compose) and t.op in (";", ":"):
            keep = needed & bound_names(t.left)
            right = self._term(t.right, rename, needed)
            left_needed = keep | (free_vars(t.right) if t.op == ":" else frozenset())
            left = self._term(t.left, rename, left_needed)
            from_caller = free_vars(t.right)
            if t.op == ":":
                from_caller = from_caller - bound_names(t.left)
            seq = SeqNode(t.op, left, right, tuple(sorted(from_caller)), keep, needed)
            seq.has_refs = _refs(left) or _refs(right)
            return seq
        if isinstance(t, A.Compose) and t.op in ("::", ":;"):
            return self._recurring(t, rename, needed)
        if is_concurrent(t):
            return self._concurrent(t, rename, needed, nested)
        raise TypeError(f"not a term: {t!r}")

    def _primitive(self, t: A.Primitive, rename: dict[str, str],
                   needed: frozenset[str]) -> Node:
        name = t.name
        if name in ("NULL", "STOP"):
            return NullNode(name)
        if name == "ABORT":
            return AbortNode()
        if name == "INF":
            return InfNode()
        if name == "RAN":
            return RanNode()
        if name == "IN":
            port = _port_name(t)
            return InNode(rename.get(port, port), t.results[0] if t.results else None, needed)
        if name == "OUT":
            port = _port_name(t)
            return OutNode(rename.get(port, port), t.args[1], tuple(self.model.domain(port)))
        if name == "DELAY":
            return DelayNode(t.args[0])
        target = t.args[0]
        assert isinstance(target, A.Var)
        return ExistsNode(target, t.results[0] if t.results else None, needed)

    def _instance(self, t: A.Instance, rename: dict[str, str], needed: frozenset[str]) -> Node:
        info = self.model.schemas.get(t.name)
        if info is None:
            raise RSStaticError([])
        # the schema's declared ports -> the names this instance uses -> the parent's
        ins = t.ins if t.ins is not None else info.ins
        outs = t.outs if t.outs is not None else info.outs
        pmap = {d: rename.get(a, a) for d, a in (*zip(info.ins, ins, strict=False),
                                                  *zip(info.outs, outs, strict=False))}
        results = t.results if t.results else ()
        result_map = tuple(zip(info.result_names, results, strict=False))
        args = _ordered_args(t, info.params)
        iface_ins = tuple(pmap.get(p, p) for p in info.ins)
        iface_outs = tuple(pmap.get(p, p) for p in info.outs)
        if info.kind == "automaton":
            assert isinstance(info.statement, A.AutomatonDecl)
            inst_needed = frozenset(r for _, r in result_map) & needed
            auto = AutomatonNode(info.statement, pmap,
                                 tuple(r for _, r in result_map) or info.result_names,
                                 inst_needed)
            if not info.params:
                return auto
            return InstanceNode(t.name, info.params, args, lambda: auto, (), needed, False,
                                iface_ins, iface_outs, self.base_env, map_results=False)
        if info.kind == "basic":
            doms = [tuple(self.model.domain(p)) for p in info.outs]
            res: list[tuple[str, tuple[Value, ...]]] = [
                (r, tuple(self.model.result_domain(spec)))
                for (_, r), spec in zip(result_map, info.results, strict=False)
                if r in needed]
            return AbstractNode(t.name, iface_ins, iface_outs, doms, res)
        # a defined schema or a restriction: compile its body once per renaming
        body_needed = frozenset(info.result_names)
        key = (t.name, tuple(sorted(pmap.items())), body_needed)
        body_term = info.body
        assert body_term is not None

        def body() -> Node:
            node = self._bodies.get(key)
            if node is None:
                node = self._term(body_term, pmap, body_needed)
                self._bodies[key] = node
            return node

        return InstanceNode(t.name, info.params, args, body, result_map, needed,
                            t.name in self.tracked, iface_ins, iface_outs, self.base_env)

    def _recurring(self, t: A.Compose, rename: dict[str, str], needed: frozenset[str]) -> Node:
        if t.op == "::":
            self.may_grow = True
        # P :: Q = P : (Q, P :: Q)      P :; Q = P : (Q ; P :; Q)      (32), (34)
        keep = needed & bound_names(t.left)
        left = self._term(t.left, rename, keep | free_vars(t.right))
        q = self._term(t.right, rename, needed)
        env_vars = tuple(sorted(free_vars(t)))  # what the caller gives every copy
        node = SeqNode(":", left, q, env_vars, keep, needed)  # right side set below
        if t.op == ":;":
            node.right = SeqNode(";", q, node, env_vars, frozenset(), needed)
        else:
            qi = Interface(q.ins, q.outs)
            self_iface = Interface(node.ins, node.outs)
            w = wire([qi, self_iface])
            maps: list[PortMap] = [{p: ("ext", p) for p in (*qi.ins, *qi.outs)},
                                   {p: ("ext", p) for p in (*self_iface.ins, *self_iface.outs)}]
            node.right = ConcNode("net", [q, node], maps, [], 0, tuple(w.ext_ins),
                                  tuple(w.ext_outs), needed)
            node.right.has_refs = _refs(q) or _refs(left)
        node.has_refs = _refs(q) or _refs(left)
        if isinstance(node.right, SeqNode):
            node.right.has_refs = node.has_refs
        return node

    def _concurrent(self, t: A.Term, rename: dict[str, str], needed: frozenset[str],
                    nested: bool) -> Node:
        comps, conn, expose, hide = concurrent_parts(t)
        ifaces = [self.interface(c) for c in comps]
        w = wire(ifaces, comps, conn, expose, hide)
        if w.diagnostics:
            raise RSStaticError(list(w.diagnostics))
        scope = None if nested else self._open_scope(comps, ifaces)
        # this scope's id: scopes opened while compiling the components count on
        scope_id = self._scope_counter
        try:
            nodes = [self._term(c, {}, needed, nested=True) for c in comps]
            inner: dict[int, Node] = {}
            fvs: dict[int, tuple[str, ...]] = {}
            if scope is not None:
                # the occurrences have said which results they read; compile each shared
                # term keeping exactly those (again if a shared term asks for more)
                compiled: dict[int, frozenset[str]] = {}
                while True:
                    todo = [k for k in scope
                            if compiled.get(k) != frozenset(self._key_needs.get(k, ()))]
                    if not todo:
                        break
                    for key_id in todo:
                        key_term = scope[key_id][0]
                        wants = frozenset(self._key_needs.get(key_id, ()))
                        compiled[key_id] = wants
                        self._compiling.add(key_id)
                        try:
                            inner[key_id] = self._term(key_term, {}, wants)
                        finally:
                            self._compiling.discard(key_id)
                        fvs[key_id] = tuple(sorted(free_vars(key_term)))
            if any(isinstance(s, A.Instance) and s.name in self._recursive
                   for c in comps for s in A.subterms(c)):
                self.may_grow = True  # a recursion through a concurrent composition
        finally:
            if scope is not None:
                self._scopes.pop()
        slot_of: dict[tuple[int, str], int] = {}
        groups: list[tuple[str, int, tuple[int, ...]]] = []

        def slot(key: tuple[int, str]) -> int:
            if key not in slot_of:
                slot_of[key] = len(slot_of)
            return slot_of[key]

        for g in w.groups:
            groups.append((g.name, slot(g.source), tuple(slot(x) for x in g.targets)))
        hidden: dict[str, int] = {}
        exposed_as = {p: n for n, p in (w.exposed or {}).items()}
        maps: list[PortMap] = [{} for _ in comps]
        for i, f in enumerate(ifaces):
            for p in (*f.ins, *f.outs):
                if (i, p) in slot_of:
                    maps[i][p] = ("own", slot_of[(i, p)])
                elif hide and p not in exposed_as:
                    if p not in hidden:
                        hidden[p] = len(slot_of) + len(hidden)
                    maps[i][p] = ("own", hidden[p])
                else:
                    outer = exposed_as.get(p, p) if hide else p
                    maps[i][p] = ("ext", rename.get(outer, outer))
        iface = w.interface
        kind = "asm" if hide else ("net" if not isinstance(t, A.Compose) else t.op)
        args = (kind, nodes, maps, groups, len(slot_of) + len(hidden),
                tuple(rename.get(p, p) for p in iface.ins),
                tuple(rename.get(p, p) for p in iface.outs), needed)
        if scope:
            return ScopeNode(*args, scope_exists=hide and self.uses_exists,
                             scope=scope_id, inner=inner, fvs=fvs,
                             base_env=self.base_env)
        node = ConcNode(*args, scope_exists=hide and self.uses_exists)
        node.has_refs = any(_refs(n) for n in nodes)
        return node

    # ------------------------------------------------------- Definition 7 sharing
    def _open_scope(self, comps: list[A.Term], ifaces: list[Interface]
                    ) -> dict[int, tuple[A.Term, frozenset[str]]] | None:
        """Find the subterms shared by two or more flattened components; push a scope."""
        shared, warnings = shareable_terms(comps, ifaces, self._shared_keys(),
                                           self.interface)
        self.warnings.extend(warnings)
        keys: dict[int, tuple[A.Term, frozenset[str]]] = {}
        by_key: dict[A.Term, int] = {}
        for k, sample in shared:
            key_id = self._next_key
            self._next_key += 1
            term = canonical_results(sample)
            keys[key_id] = (term, frozenset(bound_names(term)))
            by_key[k] = key_id
        if not keys:
            return None
        self._scope_counter += 1
        self._scopes.append((self._scope_counter, by_key))
        return keys

    def _shared_keys(self) -> set[A.Term]:
        out: set[A.Term] = set()
        for _, by_key in self._scopes:
            out.update(by_key)
        return out

    def _shared_ref(self, t: A.Term, rename: dict[str, str], needed: frozenset[str]
                    ) -> Node | None:
        found = shared_reference(t, self._scopes, self._compiling)
        if found is None:
            return None
        scope_id, key_id, result_map = found
        wants = self._key_needs.setdefault(key_id, set())
        wants.update(theirs for theirs, mine in result_map if mine in needed)
        iface = self.interface(t)
        return SharedRef(scope_id, key_id, tuple(sorted(free_vars(t))), result_map,
                         needed, tuple(rename.get(p, p) for p in iface.ins),
                         tuple(rename.get(p, p) for p in iface.outs))


def _recursive_definitions(model: Model) -> frozenset[str]:
    """Definitions that can reach themselves through instances in their bodies."""
    refs: dict[str, set[str]] = {}
    for name, info in model.schemas.items():
        body = info.body
        if body is not None:
            refs[name] = {s.name for s in A.subterms(body)
                          if isinstance(s, A.Instance) and s.name in model.schemas}
    out: set[str] = set()
    for start in refs:
        seen: set[str] = set()
        stack = list(refs[start])
        while stack:
            n = stack.pop()
            if n == start:
                out.add(start)
                break
            if n in seen or n not in refs:
                continue
            seen.add(n)
            stack.extend(refs[n])
    # anything that can reach a recursive definition may unfold it
    reaching = set(out)
    changed = True
    while changed:
        changed = False
        for name, targets in refs.items():
            if name not in reaching and targets & reaching:
                reaching.add(name)
                changed = True
    return frozenset(reaching)


Occurrences = dict[A.Term, list[tuple[int, A.Term]]]


ResultMap = tuple[tuple[str, str], ...]


def shared_reference(t: A.Term, scopes: list[tuple[int, dict[A.Term, int]]],
                     compiling: set[int]) -> tuple[int, int, ResultMap] | None:
    """Whether ``t`` is an occurrence of a shared SI of one of the open ``scopes``
    (outermost first; a key being compiled is not a reference to itself): its scope
    id, key id and result map (the SI's result name, the name here)."""
    k = share_key(t)
    for scope_id, by_key in scopes:  # the outermost scope that shares t wins
        key_id = by_key.get(k)
        if key_id is None or key_id in compiling:
            continue
        if isinstance(t, A.Instance | A.Primitive):
            result_map = tuple((f"__r{i}", r) for i, r in enumerate(t.results))
        else:
            result_map = tuple((n, n) for n in sorted(bound_names(t)))
        return scope_id, key_id, result_map
    return None


def shareable_terms(comps: list[A.Term], ifaces: list[Interface], outer: set[A.Term],
                    interface: Callable[[A.Term], Interface]
                    ) -> tuple[list[tuple[A.Term, A.Term]], list[str]]:
    """Definition 7 for a new scope over ``comps`` (with interfaces ``ifaces``): the
    ``(share key, sample occurrence)`` of every subterm that is one SI, and a warning
    for each subterm left distinct because one of its ports is connected or hidden
    inside a component (so it is not a port of that component).  The analyser and the
    kernel both decide sharing here."""
    seen_in, occurrences = shared_occurrences(comps, outer)
    shared: list[tuple[A.Term, A.Term]] = []
    warnings: list[str] = []
    for k in seen_in:
        for d, s in occurrences[k]:
            inner = interface(s)
            if not (set(inner.ins) <= set(ifaces[d].ins)
                    and set(inner.outs) <= set(ifaces[d].outs)):
                warnings.append(
                    f"Definition 7 not applied to '{_short(s)}': one of its ports is "
                    "connected or hidden inside a component, so the copies cannot be "
                    "one SI; they run as distinct SIs")
                break
        else:
            shared.append((k, occurrences[k][0][1]))
    return shared, warnings


def shared_occurrences(comps: list[A.Term], outer: set[A.Term]
                       ) -> tuple[dict[A.Term, set[int]], Occurrences]:
    """Definition 7 over the components of a new scope: the share keys that occur in two
    or more flattened components (``key -> flattened component numbers``) and each such
    key's outermost occurrences (``key -> [(component number, subterm)]``).  Keys in
    ``outer`` belong to an enclosing scope and are skipped; inside a shared subterm
    nothing is shared again, which is why the candidates are narrowed to a fixpoint."""
    flat: list[tuple[int, A.Term]] = []

    def flatten(t: A.Term, direct: int) -> None:
        if is_concurrent(t):
            for c in concurrent_parts(t)[0]:
                flatten(c, direct)
        else:
            flat.append((direct, t))

    for d, c in enumerate(comps):
        flatten(c, d)

    def count(candidates: set[A.Term] | None) -> tuple[dict[A.Term, set[int]], Occurrences]:
        seen: dict[A.Term, set[int]] = {}
        occ: Occurrences = {}
        for fi, (d, c) in enumerate(flat):
            stack = [c]
            while stack:
                s = stack.pop()
                k = share_key(s)
                if k not in outer:
                    seen.setdefault(k, set()).add(fi)
                    occ.setdefault(k, []).append((d, s))
                    if candidates is not None and k in candidates:
                        continue
                if isinstance(s, A.Compose):
                    stack.extend((s.right, s.left))
                elif isinstance(s, A.Network | A.Assemblage):
                    stack.extend(reversed(s.components))
        return seen, occ

    seen_in, occurrences = count(None)
    shared = {k for k, m in seen_in.items() if len(m) >= 2}
    while True:
        seen_in, occurrences = count(shared)
        again = {k for k in shared if len(seen_in.get(k, ())) >= 2}
        if again == shared:
            break
        shared = again
    return {k: v for k, v in seen_in.items() if k in shared}, occurrences


def share_key(t: A.Term) -> A.Term:
    """What Definition 7 compares: the term, without the result names and label of an
    instance or primitive at its top (so ``Select<x>`` and ``Select<y>`` are one)."""
    if isinstance(t, A.Instance):
        return A.Instance(t.name, t.args, t.ins, t.outs)
    if isinstance(t, A.Primitive):
        return A.Primitive(t.name, t.args)
    return t


def canonical_results(t: A.Term) -> A.Term:
    """The shared SI's term: top-level results renamed ``__r0, __r1, ...``."""
    if isinstance(t, A.Instance):
        return A.Instance(t.name, t.args, t.ins, t.outs,
                          tuple(f"__r{i}" for i in range(len(t.results))))
    if isinstance(t, A.Primitive):
        return A.Primitive(t.name, t.args, tuple(f"__r{i}" for i in range(len(t.results))))
    return t


def _refs(node: Node) -> bool:
    return bool(getattr(node, "has_refs", False))


def _short(t: A.Term) -> str:
    from ..syntax.printer import format_term

    text = format_term(t)
    return text if len(text) <= 40 else text[:37] + "..."


def _port_name(t: A.Primitive) -> str:
    port = t.args[0]
    assert isinstance(port, A.Var)
    return port.name


def _ordered_args(t: A.Instance, params: tuple[str, ...]) -> tuple[A.Expr, ...]:
    given: dict[str, A.Expr] = {}
    positional = [a.value for a in t.args if a.name is None]
    for p, v in zip(params, positional, strict=False):
        given[p] = v
    for a in t.args:
        if a.name is not None:
            given[a.name] = a.value
    return tuple(given[p] for p in params)
