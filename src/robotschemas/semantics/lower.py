"""The lowering pass: a checked term, once, in the frozen form both engines consume.

Lowering settles every static fact of a plan in one place: the free names and the
bindings each part must keep (``needed``: only the bindings some context can read are
kept), the interface of every part, the wiring of every concurrent composition (which
component port is an own slot, which reaches the parent, which connection groups
transfer), Definition 7 scopes and the references to their shared SIs, the port and
result renaming at instance boundaries, and which schemas ``EXISTS`` must see.  The
analyser builds its nodes from this form (``semantics/compile.py``) and the kernel its
blueprints (``kernel/_plan.py``); neither looks at the AST again.

Names inside a lowered part are those of the body it sits in: a body is lowered once per
schema, in the schema's own (formal) port names, and an :class:`Inst` maps them to the
names its context uses (``port_map``).  Bodies are lowered on first use, so recursion is
a cycle through :meth:`Lowering.body`.

Examples
--------
>>> from robotschemas.loader import parse_text, resolve_target
>>> model, term = resolve_target(parse_text("port a, b"), None, "IN[a]<v> : OUT[b, v]")
>>> low = Lowering(model).lower(term)
>>> type(low).__name__, low.op, low.ins, low.outs, low.left.needed
('Seq', ':', ('a',), ('b',), frozenset({'v'}))
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TypeAlias

from ..errors import RSStaticError
from ..expressions import Value, free_names
from ..syntax import ast as A
from ..syntax.check import bound_names
from ..syntax.interface import Interface, concurrent_parts, is_concurrent, term_interface, wire
from ..syntax.model import Model
from ..syntax.printer import format_term
from .scopes import canonical_results, share_key, shareable_terms, short_text

__all__ = ["Conc", "Inst", "Leaf", "Loop", "Lowered", "Lowering", "Ref", "Scope", "Seq",
           "Shared", "free_vars", "ordered_args"]


@dataclass(frozen=True, eq=False)
class Leaf:
    """A primitive: ``prim`` is its name (``NULL``, ``IN``, ``DELAY``...); ``port`` the
    port of ``IN``/``OUT``; ``var`` the result name written (``IN[p]<v>``, ``EXISTS``);
    ``expr`` the value of ``OUT`` or the time of ``DELAY``; ``target`` what ``EXISTS``
    looks for; ``domain`` the domain of ``OUT``'s port."""

    prim: str
    text: str
    needed: frozenset[str]
    ins: tuple[str, ...] = ()
    outs: tuple[str, ...] = ()
    port: str = ""
    var: str | None = None
    expr: A.Expr | None = None
    target: A.Var | None = None
    domain: tuple[Value, ...] = ()


@dataclass(frozen=True, eq=False)
class Seq:
    """``left ; right`` or ``left : right``.  ``env_vars``: the caller's names that the
    right side reads; ``keep``: names bound by the left side that the context needs."""

    op: str
    left: Lowered
    right: Lowered
    env_vars: tuple[str, ...]
    keep: frozenset[str]
    needed: frozenset[str]
    ins: tuple[str, ...]
    outs: tuple[str, ...]
    text: str = ""


@dataclass(frozen=True, eq=False)
class Loop:
    """``left :: right`` or ``left :; right`` (the defining equations (32), (34):
    ``P : (Q, P :: Q)`` and ``P : (Q ; P :; Q)``).  ``env_vars``: the caller's names every
    round sees; ``keep``: names bound by the left side that the context needs."""

    op: str
    left: Lowered
    right: Lowered
    env_vars: tuple[str, ...]
    keep: frozenset[str]
    needed: frozenset[str]
    ins: tuple[str, ...]
    outs: tuple[str, ...]
    text: str = ""


@dataclass(frozen=True, eq=False)
class Shared:
    """A shared subterm of a scope: its key id, lowered term and free names."""

    key_id: int
    term: Lowered
    fv: tuple[str, ...]
    text: str


@dataclass(frozen=True, eq=False)
class Scope:
    """A Definition 7 scope: its id and its shared subterms (by key id)."""

    id: int
    shared: dict[int, Shared]


@dataclass(frozen=True, eq=False)
class Conc:
    """A network (``kind`` ``net``), assemblage (``asm``), ``##`` or ``#``.

    ``maps[i]`` lists, for component i, ``(port, own slot index or -1, outer name)``:
    a port is either one of this composite's own slots (connected, or hidden by an
    assemblage) or the parent's port ``outer name``.  ``groups`` are the connection
    groups ``(label, source slot, target slots)``; ``slot_names`` name the own slots
    (``Component.port``).  ``scope`` is set when the composite is a Definition 7 scope.
    ``scope_exists``: an assemblage whose inside uses EXISTS (its own EXISTS scope).
    """

    kind: str
    comps: tuple[Lowered, ...]
    maps: tuple[tuple[tuple[str, int, str], ...], ...]
    groups: tuple[tuple[str, int, tuple[int, ...]], ...]
    slot_names: tuple[str, ...]
    hide: bool
    scope: Scope | None
    scope_exists: bool
    needed: frozenset[str]
    ins: tuple[str, ...]
    outs: tuple[str, ...]
    text: str = ""


@dataclass(frozen=True, eq=False)
class Ref:
    """An occurrence of a shared subterm: scope and key id, free names, and
    ``result_map`` pairs ``(name in the SI's outcome, name here)``."""

    scope_id: int
    key_id: int
    fv: tuple[str, ...]
    result_map: tuple[tuple[str, str], ...]
    needed: frozenset[str]
    ins: tuple[str, ...]
    outs: tuple[str, ...]
    text: str


@dataclass(frozen=True, eq=False)
class Inst:
    """An instance of a named schema.

    ``kind`` is the schema's (``basic``, ``automaton``, ``defined``, ``restriction``);
    ``args`` the argument expressions in parameter order; ``port_map`` pairs ``(declared
    port, port here)``; ``result_map`` pairs ``(declared result, name here)``;
    ``ins``/``outs`` the ports here; ``tracked``: EXISTS must see it alive;
    ``recursive``: the schema can reach itself (its starts count against the zero-time
    limit); ``label``: the instance's label (``... as label``), which placement on the
    nodes of a distributed run can name.  A defined schema's body is
    :meth:`Lowering.body` of ``schema``.
    """

    schema: str
    kind: str
    params: tuple[str, ...]
    args: tuple[A.Expr, ...]
    port_map: tuple[tuple[str, str], ...]
    result_map: tuple[tuple[str, str], ...]
    needed: frozenset[str]
    ins: tuple[str, ...]
    outs: tuple[str, ...]
    text: str
    tracked: bool
    recursive: bool
    statement: A.Statement
    result_names: tuple[str, ...]
    out_domains: tuple[tuple[Value, ...], ...] = ()
    result_domains: tuple[tuple[Value, ...], ...] = ()
    label: str | None = None


Lowered: TypeAlias = Leaf | Seq | Loop | Conc | Ref | Inst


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
    result: frozenset[str] = frozenset()
    for c in concurrent_parts(t)[0]:
        result |= free_vars(c)
    return result


def ordered_args(t: A.Instance, params: tuple[str, ...]) -> tuple[A.Expr, ...]:
    """The argument expressions of ``t`` in the order of ``params`` (named or not)."""
    given: dict[str, A.Expr] = {}
    positional = [a.value for a in t.args if a.name is None]
    for p, v in zip(params, positional, strict=False):
        given[p] = v
    for a in t.args:
        if a.name is not None:
            given[a.name] = a.value
    return tuple(given[p] for p in params)


@dataclass
class _OpenScope:
    id: int
    by_key: dict[A.Term, int]


@dataclass
class Lowering:
    """Lowers the terms of one program (its :class:`Model`); bodies are lowered once
    per schema and cached, so the result is a graph (recursion is a cycle)."""

    model: Model
    warnings: list[str] = field(default_factory=list)
    #: whether some state can hold ever more instances (``::``, or recursion through a
    #: concurrent composition): only then need the live-instance bound be checked
    may_grow: bool = False
    uses_exists: bool = False
    tracked: set[str] = field(default_factory=set)
    _bodies: dict[str, Lowered] = field(default_factory=dict)
    _iface: dict[int, Interface] = field(default_factory=dict)
    _scopes: list[_OpenScope] = field(default_factory=list)
    _compiling: set[int] = field(default_factory=set)
    _key_needs: dict[int, set[str]] = field(default_factory=dict)
    _next_key: int = 0
    _scope_counter: int = 0
    _samples: dict[int, A.Term] = field(default_factory=dict)  # key id -> shared term
    _cyclic: frozenset[str] = frozenset()  # definitions that can reach themselves
    _recursive: frozenset[str] = frozenset()  # ... and those that can reach them

    def __post_init__(self) -> None:
        self.base_env: dict[str, Value] = dict(self.model.enum_constants)
        self._cyclic, self._recursive = recursive_definitions(self.model)
        for info in self.model.schemas.values():
            if info.body is not None:
                self.note_term(info.body)

    def note_term(self, t: A.Term) -> None:
        """Account for the EXISTS in ``t``: which schemas must be seen alive."""
        for s in A.subterms(t):
            if isinstance(s, A.Primitive) and s.name in ("EXISTS", "LOCATE") and s.args:
                self.uses_exists = True
                target = s.args[0]
                if isinstance(target, A.Var) and target.name in self.model.schemas:
                    self.tracked.add(target.name)
                else:
                    self.tracked = set(self.model.schemas)

    @property
    def scope_count(self) -> int:
        """How many Definition 7 scopes have been lowered so far."""
        return self._scope_counter

    def interface(self, t: A.Term) -> Interface:
        key = id(t)
        found = self._iface.get(key)
        if found is None:
            found = term_interface(t, self.model, report=lambda d: None)
            self._iface[key] = found
        return found

    # --------------------------------------------------------------------- terms
    def lower(self, t: A.Term, needed: frozenset[str] = frozenset()) -> Lowered:
        """The lowered form of ``t`` (a term of the program, or one given with ``-e``);
        ``needed``: the bindings of ``t`` its context reads."""
        self.note_term(t)
        return self._term(t, needed)

    def body(self, schema: str) -> Lowered:
        """The lowered body of defined schema (or restriction) ``schema``, in its own
        port names, keeping its declared results."""
        found = self._bodies.get(schema)
        if found is None:
            info = self.model.schemas[schema]
            assert info.body is not None
            saved, self._scopes = self._scopes, []  # sharing never crosses an instance
            try:
                found = self._term(info.body, frozenset(info.result_names))
            finally:
                self._scopes = saved
            self._bodies[schema] = found
        return found

    def _term(self, t: A.Term, needed: frozenset[str], nested: bool = False) -> Lowered:
        """``nested``: ``t`` is a direct component of a concurrent composition."""
        ref = self._shared_ref(t, needed)
        if ref is not None:
            return ref
        if isinstance(t, A.Primitive):
            return self._primitive(t, needed)
        if isinstance(t, A.Instance):
            return self._instance(t, needed)
        if isinstance(t, A.Compose) and t.op in (";", ":", "::", ":;"):
            return self._sequence(t, needed)
        if is_concurrent(t):
            return self._concurrent(t, needed, nested)
        raise TypeError(f"not a term: {t!r}")

    def _sequence(self, t: A.Compose, needed: frozenset[str]) -> Lowered:
        keep = needed & bound_names(t.left)
        right = self._term(t.right, needed)
        reads = free_vars(t.right)
        left = self._term(t.left, keep | (reads if t.op != ";" else frozenset()))
        iface = self.interface(t)
        if t.op in (";", ":"):
            from_caller = reads - bound_names(t.left) if t.op == ":" else reads
            return Seq(t.op, left, right, tuple(sorted(from_caller)), keep, needed,
                       iface.ins, iface.outs)
        if t.op == "::":
            self.may_grow = True
        return Loop(t.op, left, right, tuple(sorted(free_vars(t))), keep, needed,
                    iface.ins, iface.outs)

    def _primitive(self, t: A.Primitive, needed: frozenset[str]) -> Leaf:
        name = "EXISTS" if t.name == "LOCATE" else t.name
        text = format_term(A.Primitive(t.name, t.args, t.results))
        var = t.results[0] if t.results else None
        if name in ("IN", "OUT"):
            port = t.args[0]
            assert isinstance(port, A.Var)
            if name == "IN":
                return Leaf("IN", text, needed, ins=(port.name,), port=port.name, var=var)
            return Leaf("OUT", text, needed, outs=(port.name,), port=port.name,
                        expr=t.args[1], domain=tuple(self.model.domain(port.name)))
        if name == "DELAY":
            return Leaf("DELAY", text, needed, expr=t.args[0])
        if name == "EXISTS":
            target = t.args[0]
            assert isinstance(target, A.Var)
            return Leaf(t.name, text, needed, var=var, target=target)
        return Leaf(name, text, needed)

    def _instance(self, t: A.Instance, needed: frozenset[str]) -> Inst:
        info = self.model.schemas.get(t.name)
        if info is None:
            raise RSStaticError([])
        ins = t.ins if t.ins is not None else info.ins
        outs = t.outs if t.outs is not None else info.outs
        port_map = (*zip(info.ins, ins, strict=False), *zip(info.outs, outs, strict=False))
        pm = dict(port_map)
        result_map = tuple(zip(info.result_names, t.results, strict=False))
        out_domains: tuple[tuple[Value, ...], ...] = ()
        result_domains: tuple[tuple[Value, ...], ...] = ()
        if info.kind == "basic":
            out_domains = tuple(tuple(self.model.domain(p)) for p in info.outs)
            result_domains = tuple(tuple(self.model.result_domain(spec))
                                   for spec in info.results)
        return Inst(t.name, info.kind, info.params, ordered_args(t, info.params),
                    tuple(port_map), result_map, needed,
                    tuple(pm.get(p, p) for p in info.ins),
                    tuple(pm.get(p, p) for p in info.outs),
                    format_term(A.Instance(t.name, t.args)), t.name in self.tracked,
                    t.name in self._cyclic, info.statement, info.result_names,
                    out_domains, result_domains, t.label)

    def _concurrent(self, t: A.Term, needed: frozenset[str], nested: bool) -> Conc:
        comps, conn, expose, hide = concurrent_parts(t)
        ifaces = [self.interface(c) for c in comps]
        w = wire(ifaces, comps, conn, expose, hide)
        if w.diagnostics:
            raise RSStaticError(list(w.diagnostics))
        opened = None if nested else self._open_scope(comps, ifaces)
        scope: Scope | None = None
        try:
            nodes = tuple(self._term(c, needed, nested=True) for c in comps)
            if opened is not None:
                scope = Scope(opened.id, self._lower_shared(opened))
            if any(isinstance(s, A.Instance) and s.name in self._recursive
                   for c in comps for s in A.subterms(c)):
                self.may_grow = True  # a recursion through a concurrent composition
        finally:
            if opened is not None:
                self._scopes.pop()
        slot_of: dict[tuple[int, str], int] = {}
        names: list[str] = []
        labels = [_component_label(c, i) for i, c in enumerate(comps)]

        def slot(key: tuple[int, str]) -> int:
            if key not in slot_of:
                slot_of[key] = len(names)
                names.append(f"{labels[key[0]]}.{key[1]}")
            return slot_of[key]

        groups = tuple((g.name, slot(g.source), tuple(slot(x) for x in g.targets))
                       for g in w.groups)
        hidden: dict[str, int] = {}
        exposed_as = {p: n for n, p in (w.exposed or {}).items()}
        maps: list[tuple[tuple[str, int, str], ...]] = []
        for i, f in enumerate(ifaces):
            m: list[tuple[str, int, str]] = []
            for p in (*f.ins, *f.outs):
                if (i, p) in slot_of:
                    m.append((p, slot_of[(i, p)], ""))
                elif hide and p not in exposed_as:
                    if p not in hidden:
                        hidden[p] = len(names)
                        names.append(p)
                    m.append((p, hidden[p], ""))
                else:
                    m.append((p, -1, exposed_as.get(p, p) if hide else p))
            maps.append(tuple(m))
        kind = "asm" if hide else ("net" if not isinstance(t, A.Compose) else t.op)
        iface = w.interface
        return Conc(kind, nodes, tuple(maps), groups, tuple(names), hide, scope,
                    hide and self.uses_exists, needed, iface.ins, iface.outs)

    # ------------------------------------------------------- Definition 7 sharing
    def _open_scope(self, comps: list[A.Term], ifaces: list[Interface]) -> _OpenScope | None:
        """Find the subterms shared by two or more flattened components; push a scope."""
        outer: set[A.Term] = set()
        for s in self._scopes:
            outer.update(s.by_key)
        shared, warnings = shareable_terms(comps, ifaces, outer, self.interface)
        self.warnings.extend(w for w in warnings if w not in self.warnings)
        if not shared:
            return None
        self._scope_counter += 1
        opened = _OpenScope(self._scope_counter, {})
        for k, sample in shared:
            opened.by_key[k] = self._next_key
            self._samples[self._next_key] = canonical_results(sample)
            self._next_key += 1
        self._scopes.append(opened)
        return opened

    def _lower_shared(self, opened: _OpenScope) -> dict[int, Shared]:
        """Lower each shared term keeping exactly the results its occurrences read
        (again if lowering a shared term makes another ask for more)."""
        out: dict[int, Shared] = {}
        done: dict[int, frozenset[str]] = {}
        while True:
            todo = [k for k in opened.by_key.values()
                    if done.get(k) != frozenset(self._key_needs.get(k, ()))]
            if not todo:
                return out
            for key_id in todo:
                term = self._samples[key_id]
                wants = frozenset(self._key_needs.get(key_id, ()))
                done[key_id] = wants
                self._compiling.add(key_id)
                try:
                    lowered = self._term(term, wants)
                finally:
                    self._compiling.discard(key_id)
                out[key_id] = Shared(key_id, lowered, tuple(sorted(free_vars(term))),
                                     short_text(term))

    def _shared_ref(self, t: A.Term, needed: frozenset[str]) -> Ref | None:
        """Whether ``t`` is an occurrence of a shared SI of one of the open scopes
        (the outermost that shares it wins; a key being lowered is not a reference to
        itself)."""
        if not self._scopes:
            return None
        k = share_key(t)
        for opened in self._scopes:
            key_id = opened.by_key.get(k)
            if key_id is None or key_id in self._compiling:
                continue
            if isinstance(t, A.Instance | A.Primitive):
                result_map = tuple((f"__r{i}", r) for i, r in enumerate(t.results))
            else:
                result_map = tuple((n, n) for n in sorted(bound_names(t)))
            wants = self._key_needs.setdefault(key_id, set())
            wants.update(theirs for theirs, mine in result_map if mine in needed)
            iface = self.interface(t)
            return Ref(opened.id, key_id, tuple(sorted(free_vars(t))), result_map, needed,
                       iface.ins, iface.outs, short_text(t))
        return None

    def reachable(self, root: Lowered) -> list[Lowered]:
        """Every lowered part reachable from ``root``, bodies and shared terms included
        (each once), lowering the bodies it meets."""
        seen: set[int] = set()
        out: list[Lowered] = []
        stack: list[Lowered] = [root]
        while stack:
            n = stack.pop()
            if id(n) in seen:
                continue
            seen.add(id(n))
            out.append(n)
            stack.extend(children(n, self))
        return out


def children(n: Lowered, low: Lowering) -> list[Lowered]:
    """The parts directly inside ``n`` (a defined instance's body, a scope's shared
    terms)."""
    if isinstance(n, Seq | Loop):
        return [n.left, n.right]
    if isinstance(n, Conc):
        parts = list(n.comps)
        if n.scope is not None:
            parts.extend(s.term for s in n.scope.shared.values())
        return parts
    if isinstance(n, Inst) and n.kind in ("defined", "restriction"):
        return [low.body(n.schema)]
    return []


def recursive_definitions(model: Model) -> tuple[frozenset[str], frozenset[str]]:
    """``(cyclic, reaching)``: the definitions that can reach themselves through the
    instances in their bodies, and those that can reach one of them (so their unfolding
    may go on).  Tarjan's strongly connected components, linear in the program."""
    refs: dict[str, list[str]] = {}
    for name, info in model.schemas.items():
        body = info.body
        if body is not None:
            refs[name] = list(dict.fromkeys(
                s.name for s in A.subterms(body)
                if isinstance(s, A.Instance) and s.name in model.schemas))
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    on_stack: set[str] = set()
    stack: list[str] = []
    cyclic: set[str] = set()
    for root in refs:
        if root in index:
            continue
        work: list[tuple[str, int]] = [(root, 0)]
        while work:
            v, i = work.pop()
            if i == 0:
                index[v] = low[v] = len(index)
                stack.append(v)
                on_stack.add(v)
            succ = refs.get(v, [])
            if i < len(succ):
                work.append((v, i + 1))
                w = succ[i]
                if w not in refs:
                    continue
                if w not in index:
                    work.append((w, 0))
                elif w in on_stack:
                    low[v] = min(low[v], index[w])
                continue
            if work and work[-1][0] != v:
                parent = work[-1][0]
                low[parent] = min(low[parent], low[v])
            if low[v] == index[v]:
                comp = []
                while True:
                    w = stack.pop()
                    on_stack.discard(w)
                    comp.append(w)
                    if w == v:
                        break
                if len(comp) > 1 or v in refs.get(v, ()):
                    cyclic.update(comp)
    callers: dict[str, list[str]] = {}
    for name, targets in refs.items():
        for t in targets:
            callers.setdefault(t, []).append(name)
    reaching = set(cyclic)
    todo = list(cyclic)
    while todo:
        for c in callers.get(todo.pop(), ()):
            if c not in reaching:
                reaching.add(c)
                todo.append(c)
    return frozenset(cyclic), frozenset(reaching)


def _component_label(t: A.Term, i: int) -> str:
    if isinstance(t, A.Instance | A.Primitive):
        return t.ref_name
    return f"#{i + 1}"
