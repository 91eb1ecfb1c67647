"""The resolved view of a program: its ports, schemas and definitions by name.

:func:`build_model` collects declarations (recording duplicates and reserved names as
diagnostics) and infers the ports of defined schemas whose head does not list them.
Every later stage (checks, semantics, algebra, kernel) works from a :class:`Model`.

Examples
--------
>>> from .parser import parse_program
>>> m, diags = build_model(parse_program("schema A(x)(y)\\nT = A ; A"))
>>> m.schemas["T"].kind, m.schemas["T"].ins, m.schemas["T"].outs, diags
('defined', ('x',), ('y',), [])
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass, field

from ..errors import Diagnostic, Span
from ..expressions import Value
from . import ast as A
from .interface import Interface, term_interface

__all__ = ["DEFAULT_DOMAIN", "Model", "SchemaInfo", "build_model"]

DEFAULT_DOMAIN: tuple[Value, ...] = (0, 1)


@dataclass(frozen=True)
class SchemaInfo:
    """What a name denotes: a basic schema, an automaton, a definition or a restriction."""

    name: str
    kind: str  # "basic" | "automaton" | "defined" | "restriction"
    params: tuple[str, ...]
    ins: tuple[str, ...]
    outs: tuple[str, ...]
    results: tuple[A.ResultSpec, ...]
    statement: A.Statement
    ports_declared: bool = True  # False: inferred from the body

    @property
    def result_names(self) -> tuple[str, ...]:
        return tuple(r.name for r in self.results)

    @property
    def body(self) -> A.Term | None:
        return self.statement.body if isinstance(self.statement, A.Definition) else None

    @property
    def span(self) -> Span:
        return self.statement.span


@dataclass
class Model:
    """Ports (name -> value domain) and schemas (name -> info) of a program."""

    program: A.Program
    port_domains: dict[str, tuple[Value, ...]] = field(default_factory=dict)
    schemas: dict[str, SchemaInfo] = field(default_factory=dict)
    enum_constants: dict[str, str] = field(default_factory=dict)

    def domain(self, port: str) -> tuple[Value, ...]:
        """The value domain of a port (``{0, 1}`` when no declaration names it)."""
        return self.port_domains.get(port, DEFAULT_DOMAIN)

    def result_domain(self, spec: A.ResultSpec) -> tuple[Value, ...]:
        if spec.domain is not None:
            return tuple(spec.domain.values())
        return DEFAULT_DOMAIN

    def definitions(self) -> list[str]:
        """Names of defined schemas and restrictions, in file order."""
        return [n for n, s in self.schemas.items() if s.kind in ("defined", "restriction")]

    def interface(self, name: str) -> Interface:
        info = self.schemas[name]
        return Interface(info.ins, info.outs)


def build_model(program: A.Program) -> tuple[Model, list[Diagnostic]]:
    """Resolve the declarations of ``program``; problems are returned as diagnostics."""
    model = Model(program)
    diags: list[Diagnostic] = []
    pending_defs: list[A.Definition] = []
    for stmt in program.statements:
        if isinstance(stmt, A.PortDecl):
            _declare_ports(model, stmt, diags)
            continue
        if isinstance(stmt, A.PropertyDecl):  # checked by syntax.check
            continue
        head = stmt.head
        if head.name in A.PRIMITIVES:
            diags.append(Diagnostic(
                "error", f"'{head.name}' is a reserved primitive name and cannot be redefined",
                head.span))
            continue
        if head.name in model.schemas:
            prev = model.schemas[head.name].span
            diags.append(Diagnostic(
                "error", f"duplicate definition of '{head.name}' (first defined at line "
                f"{prev.line})", head.span))
            continue
        params = head.param_names
        if len(set(params)) != len(params):
            diags.append(Diagnostic("error", f"'{head.name}' names a parameter twice", head.span))
        results = head.results or ()
        if len({r.name for r in results}) != len(results):
            diags.append(Diagnostic("error", f"'{head.name}' names a result twice", head.span))
        ins, outs = head.ins or (), head.outs or ()
        both = set(ins) & set(outs)
        if len(set(ins)) != len(ins) or len(set(outs)) != len(outs) or both:
            diags.append(Diagnostic(
                "error", f"'{head.name}' lists a port twice" if not both else
                f"port '{sorted(both)[0]}' of '{head.name}' is both an input and an output",
                head.span))
        if isinstance(stmt, A.SchemaDecl):
            kind = "basic"
        elif isinstance(stmt, A.AutomatonDecl):
            kind = "automaton"
        else:
            kind = "restriction" if stmt.restriction else "defined"
            pending_defs.append(stmt)
        model.schemas[head.name] = SchemaInfo(
            head.name, kind, params, tuple(ins), tuple(outs), tuple(results), stmt,
            ports_declared=head.ins is not None or kind in ("basic", "automaton"),
        )
    _infer_ports(model, pending_defs)
    return model, diags


def _declare_ports(model: Model, stmt: A.PortDecl, diags: list[Diagnostic]) -> None:
    waiting: list[A.PortSpec] = []
    for spec in stmt.specs:
        waiting.append(spec)
        if spec.domain is None:
            continue
        values = tuple(spec.domain.values())
        for p in waiting:
            _set_domain(model, p, values, diags)
        waiting = []
        if isinstance(spec.domain, A.EnumDomain):
            for v in spec.domain.items:
                if isinstance(v, str):
                    model.enum_constants[v] = v
    for p in waiting:
        _set_domain(model, p, DEFAULT_DOMAIN, diags)


def _set_domain(model: Model, spec: A.PortSpec, values: tuple[Value, ...],
                diags: list[Diagnostic]) -> None:
    if spec.name in model.port_domains:
        diags.append(Diagnostic("error", f"port '{spec.name}' is declared twice", spec.span))
        return
    model.port_domains[spec.name] = values


def _infer_ports(model: Model, defs: list[A.Definition]) -> None:
    """Fixpoint: ports of definitions without declared ports, from their bodies.

    Starts from "no ports" and recomputes a body's interface whenever a definition it
    names has changed (a worklist, so a chain of definitions costs one pass, in any file
    order); the number of recomputations is bounded as a round-robin of
    ``2 * len + 2`` rounds would be.
    """
    todo = [d for d in defs if not model.schemas[d.head.name].ports_declared]
    pending = {d.head.name: d for d in todo}
    users: dict[str, list[A.Definition]] = {}
    for d in todo:
        for m in {s.name for s in A.subterms(d.body) if isinstance(s, A.Instance)}:
            if m in pending:
                users.setdefault(m, []).append(d)
    queue = deque(todo)
    queued = set(pending)
    budget = (2 * len(todo) + 2) * len(todo)
    while queue and budget > 0:
        budget -= 1
        d = queue.popleft()
        queued.discard(d.head.name)
        info = model.schemas[d.head.name]
        iface = term_interface(d.body, model, strict=False)
        if (iface.ins, iface.outs) != (info.ins, info.outs):
            model.schemas[d.head.name] = SchemaInfo(
                info.name, info.kind, info.params, iface.ins, iface.outs, info.results,
                info.statement, ports_declared=False)
            for u in users.get(d.head.name, ()):
                if u.head.name not in queued:
                    queued.add(u.head.name)
                    queue.append(u)
