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

from collections.abc import Mapping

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

    def _term(self, t: A.Term, rename: dict[str, str], needed: frozenset[str]) -> Node:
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
            return SeqNode(t.op, left, right, tuple(sorted(from_caller)), keep, needed)
        if isinstance(t, A.Compose) and t.op in ("::", ":;"):
            return self._recurring(t, rename, needed)
        if is_concurrent(t):
            return self._concurrent(t, rename, needed)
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
            return OutNode(rename.get(port, port), t.args[1])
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
        return node

    def _concurrent(self, t: A.Term, rename: dict[str, str], needed: frozenset[str]) -> Node:
        comps, conn, expose, hide = concurrent_parts(t)
        ifaces = [self.interface(c) for c in comps]
        w = wire(ifaces, comps, conn, expose, hide)
        if w.diagnostics:
            raise RSStaticError(list(w.diagnostics))
        nodes = [self._term(c, {}, needed) for c in comps]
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
        return ConcNode(kind, nodes, maps, groups, len(slot_of) + len(hidden),
                        tuple(rename.get(p, p) for p in iface.ins),
                        tuple(rename.get(p, p) for p in iface.outs), needed,
                        scope_exists=hide and self.uses_exists)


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
