"""Build the analyser's node graph from the lowered form of a term.

Every static decision (interfaces, wiring, needed bindings, Definition 7 scopes and
references, renaming at instance boundaries) is taken once by the lowering pass
(:mod:`.lower`), which the kernel's plan builder consumes too.  This module only maps
each lowered part to the node that interprets it, renaming ports on the way: a lowered
body is in its schema's own port names, and a node carries the names of the context
it runs in, so a body gets one node graph per port renaming (cached, so recursion is a
cycle in the graph, through :class:`~.sequential.InstanceNode`'s lazy body).

Examples
--------
>>> from robotschemas.loader import parse_text
>>> from robotschemas.syntax.check import check_program
>>> from robotschemas.syntax.parser import parse_term
>>> model = check_program(parse_text("port a, b")).model
>>> node = Compiler(model).term(parse_term("IN[a]<v> : OUT[b, v]"))
>>> node.ins, node.outs
(('a',), ('b',))
"""

from __future__ import annotations

from collections.abc import Mapping

from ..syntax import ast as A
from ..syntax.interface import Interface, wire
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
from .lower import Conc, Inst, Leaf, Loop, Lowered, Lowering, Ref, Seq
from .sequential import InstanceNode, SeqNode
from .sharing import ScopeNode, SharedRef

__all__ = ["Compiler", "has_refs"]

Rename = Mapping[str, str]


def has_refs(n: Lowered, memo: dict[int, bool] | None = None) -> bool:
    """Whether ``n`` may hold references to shared SIs of an enclosing scope, or is a
    scope itself (Definition 7): only such nodes take part in a scope's normalisation.
    An instance's body never does (sharing never crosses an instance boundary)."""
    if isinstance(n, Ref):
        return True
    if isinstance(n, Conc):
        if n.scope is not None:
            return True
        return any(has_refs(c, memo) for c in n.comps)
    if isinstance(n, Seq | Loop):
        return has_refs(n.left, memo) or has_refs(n.right, memo)
    return False


class Compiler:
    """Builds the nodes of the terms of one program (its :class:`Model`)."""

    def __init__(self, model: Model, *, reduce: bool = True) -> None:
        self.model = model
        #: the analyser's reductions (tail handover, an instance standing for its body, a
        #: network collapsing to its last part): they keep state spaces small and change
        #: no behaviour, which a property test checks by building without them
        self.reduce = reduce
        self.lowering = Lowering(model)
        self.base_env = self.lowering.base_env
        self._bodies: dict[tuple[str, tuple[tuple[str, str], ...]], Node] = {}

    @property
    def warnings(self) -> list[str]:
        return self.lowering.warnings

    @property
    def may_grow(self) -> bool:
        """Whether some state can hold ever more instances (the live bound applies)."""
        return self.lowering.may_grow

    @property
    def uses_exists(self) -> bool:
        return self.lowering.uses_exists

    def term(self, t: A.Term, rename: Rename | None = None,
             needed: frozenset[str] = frozenset()) -> Node:
        """The node of term ``t`` whose ports are renamed by ``rename``."""
        return self.build(self.lowering.lower(t, needed), dict(rename or {}))

    def build(self, n: Lowered, rename: dict[str, str]) -> Node:
        """The node of lowered part ``n``, its ports renamed by ``rename``."""
        if isinstance(n, Leaf):
            return self._leaf(n, rename)
        if isinstance(n, Inst):
            return self._instance(n, rename)
        if isinstance(n, Seq):
            return SeqNode(n.op, self.build(n.left, rename), self.build(n.right, rename),
                           n.env_vars, n.keep, n.needed, has_refs=has_refs(n),
                           reduce=self.reduce)
        if isinstance(n, Loop):
            return self._loop(n, rename)
        if isinstance(n, Conc):
            return self._concurrent(n, rename)
        assert isinstance(n, Ref)
        return SharedRef(n.scope_id, n.key_id, n.fv, n.result_map, n.needed,
                         _renamed(n.ins, rename), _renamed(n.outs, rename))

    def _leaf(self, n: Leaf, rename: dict[str, str]) -> Node:
        prim = n.prim
        if prim in ("NULL", "STOP"):
            return NullNode(prim)
        if prim == "ABORT":
            return AbortNode()
        if prim == "INF":
            return InfNode()
        if prim == "RAN":
            return RanNode()
        if prim == "IN":
            return InNode(rename.get(n.port, n.port), n.var, n.needed)
        if prim == "OUT":
            assert n.expr is not None
            return OutNode(rename.get(n.port, n.port), n.expr, n.domain)
        if prim == "DELAY":
            assert n.expr is not None
            return DelayNode(n.expr)
        assert n.target is not None
        return ExistsNode(n.target, n.var, n.needed)

    def _instance(self, n: Inst, rename: dict[str, str]) -> Node:
        # the schema's declared ports -> the names this instance uses -> the parent's
        pmap = {d: rename.get(a, a) for d, a in n.port_map}
        ins, outs = _renamed(n.ins, rename), _renamed(n.outs, rename)
        if n.kind == "automaton":
            assert isinstance(n.statement, A.AutomatonDecl)
            names = tuple(r for _, r in n.result_map)
            auto = AutomatonNode(n.statement, pmap, names or n.result_names,
                                 frozenset(names) & n.needed)
            if not n.params:
                return auto
            return InstanceNode(n.schema, n.params, n.args, lambda: auto, (), n.needed,
                                False, ins, outs, self.base_env, map_results=False,
                                recursive=n.recursive, reduce=self.reduce)
        if n.kind == "basic":
            res = [(r, dom) for (_, r), dom in zip(n.result_map, n.result_domains,
                                                  strict=False) if r in n.needed]
            return AbstractNode(n.schema, ins, outs, n.out_domains, res)
        key = (n.schema, tuple(sorted(pmap.items())))

        def body() -> Node:
            node = self._bodies.get(key)
            if node is None:
                node = self.build(self.lowering.body(n.schema), pmap)
                self._bodies[key] = node
            return node

        return InstanceNode(n.schema, n.params, n.args, body, n.result_map, n.needed,
                            n.tracked, ins, outs, self.base_env, recursive=n.recursive,
                            reduce=self.reduce)

    def _loop(self, n: Loop, rename: dict[str, str]) -> Node:
        # P :: Q = P : (Q, P :: Q)      P :; Q = P : (Q ; P :; Q)      (32), (34)
        refs = has_refs(n)
        left = self.build(n.left, rename)
        q = self.build(n.right, rename)
        node = SeqNode(":", left, None, n.env_vars, n.keep, n.needed, has_refs=refs,
                       loop=n.op, ports=(q.ins, q.outs), reduce=self.reduce)
        if n.op == ":;":
            node.close_loop(SeqNode(";", q, node, n.env_vars, frozenset(), n.needed,
                                    has_refs=refs, reduce=self.reduce))
        else:
            qi, self_iface = Interface(q.ins, q.outs), Interface(node.ins, node.outs)
            w = wire([qi, self_iface])
            maps: list[PortMap] = [{p: ("ext", p) for p in (*qi.ins, *qi.outs)},
                                   {p: ("ext", p) for p in (*self_iface.ins,
                                                           *self_iface.outs)}]
            node.close_loop(ConcNode("net", [q, node], maps, [], 0, tuple(w.ext_ins),
                                     tuple(w.ext_outs), n.needed, has_refs=refs,
                                     reduce=self.reduce))
        return node

    def _concurrent(self, n: Conc, rename: dict[str, str]) -> Node:
        # components see the composite's own names: renaming happens at its boundary
        nodes = [self.build(c, {}) for c in n.comps]
        maps: list[PortMap] = [
            {p: (("own", own) if own >= 0 else ("ext", rename.get(outer, outer)))
             for p, own, outer in m}
            for m in n.maps]
        args = (n.kind, nodes, maps, list(n.groups), len(n.slot_names),
                _renamed(n.ins, rename), _renamed(n.outs, rename), n.needed)
        if n.scope is not None:
            inner = {k: self.build(s.term, {}) for k, s in n.scope.shared.items()}
            fvs = {k: s.fv for k, s in n.scope.shared.items()}
            return ScopeNode(*args, scope_exists=n.scope_exists, scope=n.scope.id,
                             inner=inner, fvs=fvs, base_env=self.base_env)
        return ConcNode(*args, scope_exists=n.scope_exists, has_refs=has_refs(n),
                        reduce=self.reduce)


def _renamed(names: tuple[str, ...], rename: Mapping[str, str]) -> tuple[str, ...]:
    return tuple(rename.get(p, p) for p in names)
