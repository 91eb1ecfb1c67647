"""Build the blueprints the kernel instantiates from the lowered form of a term.

Every static decision (interfaces, wiring, needed bindings, Definition 7 scopes and
references, renaming at instance boundaries) is taken once by the lowering pass
(``semantics/lower.py``), which the analyser's node builder consumes too.  This module
maps each lowered part to its blueprint: the process class that runs it and what it
needs at run time (compiled expressions, trace sites).  Ports are resolved at run time
through dictionaries, so a body needs no renaming: an instance maps its schema's
declared ports to the slots its context gives it.

Every basic schema the target can reach must be runnable: an ``automaton`` block or a
Python implementation.  An abstract one is reported here, before the run.

A distributed run passes a :class:`Placement`, which may wrap the blueprint of an
instance placed on another node in a remote one (``robotschemas.distributed``); the
blueprints are built in the same order on every node, so their sites agree.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, Protocol

from .._limits import deep_recursion
from ..errors import Diagnostic, RSStaticError
from ..expressions import Value, format_value
from ..semantics import lower as L
from ..syntax import ast as A
from ..syntax.check import bound_names
from ..syntax.model import Model
from . import _automaton, _leaves, _operators, _python, _sharing
from ._fastexpr import Compiled, compile_expr
from .api import SchemaImpl

__all__ = ["BP", "ConcBP", "InstBP", "LeafBP", "LoopBP", "Placement", "Plan", "RefBP",
           "SeqBP", "compile_plan"]


class BP:
    """A blueprint: the static part of a process, shared by all its activations."""

    cls: type = object
    text = ""


class LeafBP(BP):
    __slots__ = ("cls", "expr", "fn", "name", "port", "site", "target", "text", "var")

    def __init__(self, cls: type, name: str, text: str, site: int, port: str = "",
                 var: str | None = None, expr: A.Expr | None = None,
                 target: A.Var | None = None) -> None:
        self.cls, self.name, self.text, self.site = cls, name, text, site
        self.port, self.var, self.expr, self.target = port, var, expr, target
        self.fn: Compiled | None = compile_expr(expr) if expr is not None else None

    def label_for(self, value: Value) -> str:
        """The label of an ``OUT`` activation that writes ``value`` (made only when the
        trace is read: the kernel records the blueprint and the value)."""
        return f"OUT[{self.port}, {format_value(value)}]"


class SeqBP(BP):
    """``P ; Q`` or ``P : Q``; ``keep``: P's bindings its context reads (when none, the
    sequence hands over to Q once P has ended)."""

    __slots__ = ("cls", "keep", "left", "op", "right")

    def __init__(self, cls: type, op: str, left: BP, right: BP,
                 keep: frozenset[str] = frozenset()) -> None:
        self.cls, self.op, self.left, self.right, self.keep = cls, op, left, right, keep


class LoopBP(BP):
    __slots__ = ("cls", "left", "op", "right")

    def __init__(self, cls: type, op: str, left: BP, right: BP) -> None:
        self.cls, self.op, self.left, self.right = cls, op, left, right


class ConcBP(BP):
    """A network, assemblage, ``##`` or ``#``.

    ``maps[i]`` lists, for component i, ``(port, own slot index or -1, outer name)``;
    ``groups`` are ``(label, source slot, target slots)``.  A scope (Definition 7) has
    ``scope_id > 0`` and the blueprints of its shared subterms in ``inner``.
    """

    __slots__ = ("cls", "comps", "fvs", "groups", "hide", "inner", "kind", "maps",
                 "scope_id", "slot_names")

    def __init__(self, cls: type, kind: str, comps: list[BP],
                 maps: list[list[tuple[str, int, str]]],
                 groups: list[tuple[str, int, tuple[int, ...]]], slot_names: list[str],
                 hide: bool, scope_id: int = 0, inner: dict[int, BP] | None = None,
                 fvs: dict[int, tuple[str, ...]] | None = None) -> None:
        self.cls, self.kind, self.comps, self.maps = cls, kind, comps, maps
        self.groups, self.slot_names, self.hide = groups, slot_names, hide
        self.scope_id, self.inner, self.fvs = scope_id, inner or {}, fvs or {}


class InstBP(BP):
    """An instance of a named schema: defined (a body), automaton or Python."""

    __slots__ = ("arg_fns", "args", "auto", "bodies", "cls", "impl", "kind", "params",
                 "port_map", "recursive", "result_map", "schema", "site", "text")

    def __init__(self, cls: type, schema: str, kind: str, params: tuple[str, ...],
                 args: tuple[A.Expr, ...], port_map: tuple[tuple[str, str], ...],
                 result_map: tuple[tuple[str, str], ...], text: str, site: int,
                 bodies: dict[str, BP | None], impl: SchemaImpl | None = None,
                 auto: Any = None, recursive: bool = False) -> None:
        self.cls, self.schema, self.kind, self.params, self.args = cls, schema, kind, params, args
        self.port_map, self.result_map, self.text, self.site = port_map, result_map, text, site
        self.bodies, self.impl, self.auto = bodies, impl, auto
        self.recursive = recursive  # a definition that can reach itself (zero-time limit)
        self.arg_fns = tuple(zip(params, (compile_expr(a) for a in args), strict=True))

    @property
    def body(self) -> BP:
        body = self.bodies[self.schema]
        assert body is not None
        return body


class RefBP(BP):
    """An occurrence of a shared subterm (Definition 7)."""

    __slots__ = ("cls", "fv", "key_id", "result_map", "scope_id", "text")

    def __init__(self, cls: type, scope_id: int, key_id: int, fv: tuple[str, ...],
                 result_map: tuple[tuple[str, str], ...], text: str) -> None:
        self.cls, self.scope_id, self.key_id, self.fv = cls, scope_id, key_id, fv
        self.result_map, self.text = result_map, text


class Placement(Protocol):
    """Where the instances of a distributed run go (``robotschemas.distributed``)."""

    def wrap(self, n: L.Inst, bp: InstBP) -> BP:
        """The blueprint that stands for instance ``n`` (built as ``bp``) here."""
        ...


@dataclass
class Plan:
    """A compiled run target."""

    model: Model
    root: BP
    ins: tuple[str, ...]
    outs: tuple[str, ...]
    base_env: dict[str, Value]
    sites: list[str] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)


def compile_plan(model: Model, term: A.Term, impls: Mapping[str, SchemaImpl],
                 placement: Placement | None = None) -> Plan:
    """Lower ``term`` (checked against ``model``) and build its blueprints with the
    Python ``impls`` (and, for a distributed run, ``placement``).

    Raises :class:`RSStaticError` listing every basic schema the term can reach that
    has no implementation, and every Python implementation that disagrees with its
    declaration.
    """
    low = L.Lowering(model)
    with deep_recursion():
        lowered = low.lower(term, frozenset(bound_names(term)))
        c = _Builder(model, impls, low, placement)
        for part in low.reachable(lowered):  # report every schema that cannot run, once
            if isinstance(part, L.Inst) and part.kind in ("basic", "automaton"):
                c.check_impl(part)
        if c.errors:
            raise RSStaticError(c.errors)
        root = c.build(lowered)
    for name, impl in sorted(impls.items()):
        info = model.schemas.get(name)
        if info is None:
            c.warnings.append(f"the Python schema '{name}' ({impl.where}) is declared "
                              "nowhere in the program; it is not used")
        elif info.kind in ("defined", "restriction"):
            c.warnings.append(f"'{name}' is defined in RS; its Python implementation "
                              f"({impl.where}) is not used")
    return Plan(model, root, lowered.ins, lowered.outs, low.base_env, c.sites,
                [*low.warnings, *c.warnings])


class _Builder:
    def __init__(self, model: Model, impls: Mapping[str, SchemaImpl],
                 low: L.Lowering, placement: Placement | None = None) -> None:
        self.model = model
        self.placement = placement
        self.impls = impls
        self.low = low
        self.bodies: dict[str, BP | None] = {}
        self.autos: dict[str, _automaton.AutoProgram] = {}
        self.sites: list[str] = []
        self.errors: list[Diagnostic] = []
        self.warnings: list[str] = []
        self._reported: set[str] = set()

    def site(self, text: str) -> int:
        self.sites.append(text)
        return len(self.sites) - 1

    # ------------------------------------------------------------------- parts
    def build(self, n: L.Lowered) -> BP:
        if isinstance(n, L.Leaf):
            return self._leaf(n)
        if isinstance(n, L.Inst):
            return self._instance(n)
        if isinstance(n, L.Seq):
            return SeqBP(_operators.SeqProc, n.op, self.build(n.left), self.build(n.right),
                         n.keep)
        if isinstance(n, L.Loop):
            cls = _operators.AsyncLoopProc if n.op == "::" else _operators.SyncLoopProc
            return LoopBP(cls, n.op, self.build(n.left), self.build(n.right))
        if isinstance(n, L.Conc):
            return self._concurrent(n)
        assert isinstance(n, L.Ref)
        return RefBP(_sharing.RefProc, n.scope_id, n.key_id, n.fv, n.result_map, n.text)

    def _leaf(self, n: L.Leaf) -> BP:
        site = self.site(n.text)
        prim = n.prim
        cls = {"NULL": _leaves.NullProc, "STOP": _leaves.NullProc,
               "ABORT": _leaves.AbortProc, "INF": _leaves.InfProc, "RAN": _leaves.RanProc,
               "IN": _leaves.InProc, "OUT": _leaves.OutProc, "DELAY": _leaves.DelayProc
               }.get(prim, _leaves.ExistsProc)
        return LeafBP(cls, prim, n.text, site, port=n.port, var=n.var, expr=n.expr,
                      target=n.target)

    def _instance(self, n: L.Inst) -> BP:
        bp = self._instance_bp(n)
        return bp if self.placement is None else self.placement.wrap(n, bp)

    def _instance_bp(self, n: L.Inst) -> InstBP:
        site = self.site(n.text)

        def make(cls: type, kind: str, impl: SchemaImpl | None = None,
                 auto: Any = None) -> InstBP:
            return InstBP(cls, n.schema, kind, n.params, n.args, n.port_map, n.result_map,
                          n.text, site, self.bodies, impl, auto, n.recursive)

        if n.kind in ("defined", "restriction"):
            if n.schema not in self.bodies:
                self.bodies[n.schema] = None  # recursion: the body is being built
                self.bodies[n.schema] = self.build(self.low.body(n.schema))
            return make(_operators.InstanceProc, "defined")
        if n.kind == "automaton":
            assert isinstance(n.statement, A.AutomatonDecl)
            auto = self.autos.get(n.schema)
            if auto is None:
                auto = self.autos[n.schema] = _automaton.AutoProgram(n.statement)
            return make(_automaton.AutoProc, "automaton", auto=auto)
        return make(_python.PyProc, "python", impl=self.impls.get(n.schema))

    def check_impl(self, n: L.Inst) -> None:
        """Report, once per schema, a basic schema that cannot run as declared."""
        impl = self.impls.get(n.schema)
        info = self.model.schemas[n.schema]
        if n.kind == "automaton":
            if impl is not None:
                self._error(n.schema, f"schema '{n.schema}' has an automaton block and a "
                            f"Python implementation ({impl.where}); keep one", n.statement)
            return
        if impl is None:
            self._error(n.schema, f"schema '{n.schema}' is declared but implemented "
                        "nowhere: give it an automaton block or a Python implementation "
                        "(rs run --schemas MODULE.py)", n.statement)
            return
        problem = impl.mismatch(info)
        if problem is not None:
            self._error(n.schema, problem, n.statement)

    def _error(self, name: str, message: str, node: A.Statement) -> None:
        if name in self._reported:
            return
        self._reported.add(name)
        head = getattr(node, "head", None)
        span = head.span if head is not None else node.span
        self.errors.append(Diagnostic("error", message, span))

    def _concurrent(self, n: L.Conc) -> BP:
        nodes = [self.build(c) for c in n.comps]
        maps = [list(m) for m in n.maps]
        groups = list(n.groups)
        names = list(n.slot_names)
        if n.scope is not None:
            inner = {k: self.build(s.term) for k, s in n.scope.shared.items()}
            fvs = {k: s.fv for k, s in n.scope.shared.items()}
            return ConcBP(_sharing.ScopeProc, n.kind, nodes, maps, groups, names, n.hide,
                          n.scope.id, inner, fvs)
        return ConcBP(_operators.ConcProc, n.kind, nodes, maps, groups, names, n.hide)
