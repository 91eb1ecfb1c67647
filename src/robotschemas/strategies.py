"""Hypothesis strategies that generate valid RS expressions, terms and programs.

Use them to property-test your own plans and tools::

    from hypothesis import given
    from robotschemas.strategies import closed_terms, terms
    from robotschemas.syntax.parser import parse_term
    from robotschemas.syntax.printer import format_term

    @given(terms())
    def test_round_trip(t):
        assert parse_term(format_term(t)) == t

Every strategy generates only ASTs that the notation can express, so printing and parsing
gives the same AST back: no negative :class:`~robotschemas.syntax.ast.Num` (``-3`` is
``Unary("-", Num(3))``), no infinite or NaN floats, no names that are reserved words,
``true``/``false`` or (for schemas) primitive names, a one-component network always with
a ``connect`` block (``( T )`` alone is grouping), port lists of instances always in
pairs (a head may give its input list alone).

:func:`terms` and :func:`programs` are *syntactically* valid (they may name undefined
schemas); :func:`closed_terms` are also *statically* valid: wrapped as a definition they
pass :func:`~robotschemas.syntax.check.check_program`.  This module needs the
``hypothesis`` package; ``import robotschemas`` does not import it.
"""

from __future__ import annotations

import dataclasses
import re
import string
from collections.abc import Sequence
from typing import Any

from hypothesis import strategies as st

from .expressions import FUNCTIONS
from .syntax import ast as A
from .syntax.check import bound_names
from .syntax.guards import starts_at_once
from .syntax.interface import term_interface
from .syntax.model import Model
from .syntax.printer import RESERVED_WORDS

__all__ = [
    "RESERVED_NAMES",
    "arithmetic_expressions",
    "closed_terms",
    "domains",
    "expressions",
    "heads",
    "identifiers",
    "programs",
    "statements",
    "terms",
]

#: Names no generated identifier takes: reserved words, ``true``/``false``, primitives.
RESERVED_NAMES = frozenset(RESERVED_WORDS | {"true", "false"} | set(A.PRIMITIVES))

_FIRST = string.ascii_letters + "_"
_REST = string.ascii_letters + string.digits + "_"
_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")


def identifiers(max_size: int = 6) -> st.SearchStrategy[str]:
    """Any name of the notation that is not in :data:`RESERVED_NAMES`."""
    if not isinstance(max_size, int) or max_size < 1:
        raise TypeError(f"max_size must be a positive int, not {max_size!r}")
    return st.builds(lambda a, b: a + b, st.sampled_from(_FIRST),
                     st.text(_REST, max_size=max_size - 1)).filter(
                         lambda s: s not in RESERVED_NAMES)


def _pool(names: Sequence[str] | None, what: str, default: st.SearchStrategy[str]
          ) -> st.SearchStrategy[str]:
    if names is None:
        return default
    if isinstance(names, str) or not all(isinstance(n, str) for n in names) or not names:
        raise TypeError(f"{what} must be a non-empty sequence of names, not {names!r}")
    bad = [n for n in names if n in RESERVED_NAMES or not _NAME.match(n)]
    if bad:
        raise ValueError(f"{what}: {bad[0]!r} is not a usable name")
    return st.sampled_from(tuple(names))


# ------------------------------------------------------------------ expressions

def _strings() -> st.SearchStrategy[str]:
    return st.text(st.characters(exclude_categories=["Cs"], exclude_characters="\x00"),
                   max_size=6)


def expressions(
    names: Sequence[str] | None = ("x", "y", "n"),
    *,
    max_leaves: int = 8,
    floats: bool = True,
    strings: bool = True,
) -> st.SearchStrategy[A.Expr]:
    """Expressions over ``names``: literals, names, every operator, function calls.

    They are well formed, not necessarily well typed: ``"a" * true`` is generated, and
    evaluating it is an error (that is what the evaluator's error tests want).
    """
    leaves: list[st.SearchStrategy[A.Expr]] = [
        st.builds(A.Num, st.integers(0, 10**6)),
        st.builds(A.Bool, st.booleans()),
        st.builds(A.Var, _pool(names, "names", identifiers())),
    ]
    if floats:
        leaves.append(st.builds(A.Num, st.floats(0, 1e6, allow_nan=False,
                                                 allow_infinity=False)))
    if strings:
        leaves.append(st.builds(A.Str, _strings()))
    ops = sorted({"+", "-", "*", "/", "%", "^", "<", "<=", ">", ">=", "==", "!=",
                  "and", "or"})

    def extend(inner: st.SearchStrategy[A.Expr]) -> st.SearchStrategy[A.Expr]:
        return st.one_of(
            st.builds(A.Unary, st.sampled_from(["-", "+", "not"]), inner),
            st.builds(A.BinOp, st.sampled_from(ops), inner, inner),
            st.builds(A.Call, st.sampled_from(sorted(FUNCTIONS)),
                      st.lists(inner, max_size=3).map(tuple)),
        )

    return st.recursive(st.one_of(leaves), extend, max_leaves=max_leaves)


def arithmetic_expressions(
    names: Sequence[str] | None = ("x", "y"), *, max_leaves: int = 10, division: bool = False
) -> st.SearchStrategy[A.Expr]:
    """Integer expressions with ``+ - *`` (and ``/ %`` when ``division``), unary ``-``
    and small powers: for laws such as "evaluation agrees with integer arithmetic"."""
    leaf = st.one_of(st.builds(A.Num, st.integers(0, 50)),
                     st.builds(A.Var, _pool(names, "names", identifiers())))
    ops = ["+", "-", "*", "/", "%"] if division else ["+", "-", "*"]

    def extend(inner: st.SearchStrategy[A.Expr]) -> st.SearchStrategy[A.Expr]:
        return st.one_of(
            st.builds(A.BinOp, st.sampled_from(ops), inner, inner),
            st.builds(A.Unary, st.just("-"), inner),
            st.builds(lambda b, k: A.BinOp("^", b, A.Num(k)), inner, st.integers(0, 3)),
        )

    return st.recursive(leaf, extend, max_leaves=max_leaves)


# ------------------------------------------------------------------------ terms

def _port_lists(ports: st.SearchStrategy[str]) -> st.SearchStrategy[Any]:
    plist = st.lists(ports, max_size=2).map(tuple)
    return st.one_of(st.just((None, None)), st.tuples(plist, plist))


def _instances(names: st.SearchStrategy[str], ports: st.SearchStrategy[str],
               exprs: st.SearchStrategy[A.Expr], labels: bool) -> st.SearchStrategy[A.Term]:
    arg = st.builds(A.Arg, st.one_of(st.none(), identifiers(3)), exprs)
    label = st.one_of(st.none(), identifiers(3)) if labels else st.none()
    return st.builds(
        lambda name, args, pl, res, lab: A.Instance(name, tuple(args), pl[0], pl[1],
                                                    tuple(res), lab),
        names, st.lists(arg, max_size=3), _port_lists(ports),
        st.lists(identifiers(3), max_size=2), label)


def _primitives(ports: st.SearchStrategy[str], exprs: st.SearchStrategy[A.Expr],
                names: st.SearchStrategy[str]) -> st.SearchStrategy[A.Term]:
    res = st.lists(identifiers(3), max_size=1).map(tuple)
    port = ports.map(A.Var)
    return st.one_of(
        st.sampled_from(["NULL", "ABORT", "INF", "STOP", "RAN"]).map(A.Primitive),
        st.builds(lambda p, r: A.Primitive("IN", (p,), r), port, res),
        st.builds(lambda p, e: A.Primitive("OUT", (p, e)), port, exprs),
        st.builds(lambda e: A.Primitive("DELAY", (e,)), exprs),
        st.builds(lambda k, s, r: A.Primitive(k, (A.Var(s),), r),
                  st.sampled_from(["EXISTS", "LOCATE"]), names, res),
    )


def _connections(refs: st.SearchStrategy[str], ports: st.SearchStrategy[str]
                 ) -> st.SearchStrategy[tuple[A.Connection, ...] | None]:
    ref = st.builds(A.PortRef, refs, ports)
    return st.one_of(st.none(), st.lists(st.builds(A.Connection, ref, ref), max_size=3)
                     .map(tuple))


def terms(
    max_leaves: int = 8,
    names: Sequence[str] | None = ("A", "B", "C"),
    ports: Sequence[str] | None = ("p", "q", "r"),
    primitives: bool = True,
    *,
    labels: bool = True,
) -> st.SearchStrategy[A.Term]:
    """Process terms over instances of ``names`` (with arguments, port lists, results and
    ``as`` labels) and, when ``primitives``, every primitive; combined by every operator,
    networks and assemblages with ``connect`` and ``expose`` blocks.

    Syntactically valid; static validity is not attempted (see :func:`closed_terms`).
    """
    if not isinstance(max_leaves, int) or max_leaves < 1:
        raise TypeError(f"max_leaves must be a positive int, not {max_leaves!r}")
    name_st = _pool(names, "names", identifiers())
    port_st = _pool(ports, "ports", identifiers(3))
    exprs = expressions(max_leaves=3)
    leaf = _instances(name_st, port_st, exprs, labels)
    if primitives:
        leaf = st.one_of(leaf, _primitives(port_st, exprs, name_st))
    conns = _connections(name_st, port_st)
    expose = st.one_of(st.none(), st.lists(
        st.builds(A.Exposure, st.builds(A.PortRef, name_st, port_st), port_st), max_size=2
    ).map(tuple))

    def extend(inner: st.SearchStrategy[A.Term]) -> st.SearchStrategy[A.Term]:
        net = st.builds(lambda cs, c: A.Network(tuple(cs), c),
                        st.lists(inner, min_size=2, max_size=3), conns)
        net1 = st.builds(lambda c, k: A.Network((c,), k), inner,
                         conns.map(lambda c: c or ()))
        asm = st.builds(lambda cs, c, e: A.Assemblage(tuple(cs), c, e),
                        st.lists(inner, max_size=3), conns, expose)
        return st.one_of(st.builds(A.Compose, st.sampled_from(A.OPERATORS), inner, inner),
                         net, net1, asm)

    return st.recursive(leaf, extend, max_leaves=max_leaves)


# ----------------------------------------------------------------- closed terms

_EMPTY_MODEL = Model(A.Program(()))
_DELAY1 = A.Primitive("DELAY", (A.Num(1),))


def _label_first_leaf(t: A.Term, label: str) -> A.Term:
    if isinstance(t, A.Primitive | A.Instance):
        return dataclasses.replace(t, label=label)
    if isinstance(t, A.Compose):
        return dataclasses.replace(t, left=_label_first_leaf(t.left, label))
    assert isinstance(t, A.Network | A.Assemblage)
    first = _label_first_leaf(t.components[0], label)
    return dataclasses.replace(t, components=(first, *t.components[1:]))


class _Closed:
    """The generator behind :func:`closed_terms` (inputs and outputs never share names,
    so no composition can join or confuse them; every used name is bound first)."""

    def __init__(self, draw: Any, ins: tuple[str, ...], outs: tuple[str, ...],
                 values: tuple[int, ...], max_delay: int, networks: bool) -> None:
        self.draw, self.ins, self.outs, self.values = draw, ins, outs, values
        self.max_delay, self.networks = max_delay, networks
        self.labels = 0

    def leaf(self, env: frozenset[str]) -> A.Term:
        d = self.draw
        kind = d(st.sampled_from(["NULL", "ABORT", "INF", "STOP", "RAN", "IN", "OUT", "DELAY"]))
        if kind == "IN":
            res = d(st.lists(st.sampled_from(["v", "w"]), max_size=1))
            return A.Primitive("IN", (A.Var(d(st.sampled_from(self.ins))),), tuple(res))
        if kind == "OUT":
            value: A.Expr = d(st.one_of(
                st.sampled_from(self.values).map(A.Num),
                *([st.sampled_from(sorted(env)).map(A.Var)] if env else [])))
            return A.Primitive("OUT", (A.Var(d(st.sampled_from(self.outs))), value))
        if kind == "DELAY":
            return A.Primitive("DELAY", (A.Num(d(st.integers(0, self.max_delay))),))
        return A.Primitive(kind)

    def term(self, budget: int, env: frozenset[str]) -> A.Term:
        d = self.draw
        if budget <= 1 or d(st.integers(0, 3)) == 0:
            return self.leaf(env)
        kinds = ["op", "op", "net", "asm"] if self.networks else ["op"]
        kind = d(st.sampled_from(kinds))
        if kind == "op":
            op = d(st.sampled_from(A.OPERATORS))
            split = d(st.integers(1, budget - 1))
            left = self.term(split, env)
            renv = env | bound_names(left) if op in (":", "::", ":;") else env
            right = self.term(budget - split, frozenset(renv))
            if (op == "::" and starts_at_once(left, {})) or (
                    op == ":;" and starts_at_once(left, {}) and starts_at_once(right, {})):
                left = A.Compose(";", _DELAY1, left)  # a recurring operator must be guarded
            return A.Compose(op, left, right)
        n = d(st.integers(1 if kind == "asm" else 2, max(2, min(3, budget))))
        comps = [self.term(max(1, budget // n), env) for _ in range(n)]
        return self.concurrent(kind, comps)

    def concurrent(self, kind: str, comps: list[A.Term]) -> A.Term:
        d = self.draw
        connect: tuple[A.Connection, ...] | None = None
        refs: dict[int, str] = {}

        def ref(i: int) -> str:
            if i not in refs:  # a label given inside is unique already: reuse it
                given = [s.label for s in A.subterms(comps[i])
                         if isinstance(s, A.Primitive) and s.label]
                if given:
                    refs[i] = given[0]
                else:
                    self.labels += 1
                    refs[i] = f"c{self.labels}"
                    comps[i] = _label_first_leaf(comps[i], refs[i])
            return refs[i]

        ifaces = [term_interface(c, _EMPTY_MODEL) for c in comps]
        pairs = [(i, o, j, p) for i, fi in enumerate(ifaces) for o in fi.outs
                 for j, fj in enumerate(ifaces) if j != i for p in fj.ins]
        if len(comps) == 1 or d(st.booleans()):
            chosen = d(st.lists(st.sampled_from(pairs), max_size=2, unique=True)) if pairs \
                else []
            connect = tuple(A.Connection(A.PortRef(ref(i), o), A.PortRef(ref(j), p))
                            for i, o, j, p in chosen)
        if kind == "net":
            return A.Network(tuple(comps), connect)
        used = {(c.source.component, c.source.port) for c in connect or ()}
        used |= {(c.target.component, c.target.port) for c in connect or ()}
        free = [(i, p) for i, f in enumerate(ifaces) for p in (*f.ins, *f.outs)
                if (refs.get(i), p) not in used]
        expose = None
        if free and d(st.booleans()):
            picked = d(st.lists(st.sampled_from(free), max_size=2, unique=True))
            expose = tuple(A.Exposure(A.PortRef(ref(i), p), p) for i, p in picked)
        return A.Assemblage(tuple(comps), connect, expose)


def closed_terms(
    max_leaves: int = 6,
    *,
    ins: Sequence[str] = ("a", "b"),
    outs: Sequence[str] = ("x", "y"),
    values: Sequence[int] = (0, 1),
    max_delay: int = 2,
    networks: bool = True,
) -> st.SearchStrategy[A.Term]:
    """Statically valid terms over the primitives only.

    Leaves are ``NULL ABORT INF STOP RAN``, ``IN[a]<v>`` (``a`` from ``ins``), ``OUT[x, e]``
    (``x`` from ``outs``, ``e`` one of ``values`` or a name bound before it by ``:``,
    ``::`` or ``:;``) and ``DELAY[n]`` (``0 <= n <= max_delay``); they are combined by
    every operator and, when ``networks``, by networks and assemblages with ``connect``
    and ``expose`` blocks (components referred to there get fresh ``as`` labels ``c1``,
    ``c2``, ...).  Input and output port names are disjoint, so no sequential composition
    uses a port both ways; a recurring operator whose left side could end at once gets a
    ``DELAY[1] ;`` guard.  ``Definition(Head("T"), t)`` passes ``check_program``.
    """
    if not isinstance(max_leaves, int) or max_leaves < 1:
        raise TypeError(f"max_leaves must be a positive int, not {max_leaves!r}")
    ins_t, outs_t = tuple(ins), tuple(outs)
    if not ins_t or not outs_t or set(ins_t) & set(outs_t):
        raise ValueError("ins and outs must be non-empty and disjoint")
    if not values or not all(isinstance(v, int) and v >= 0 for v in values):
        raise ValueError("values must be non-negative ints")

    @st.composite
    def build(draw: Any) -> A.Term:
        gen = _Closed(draw, ins_t, outs_t, tuple(values), max_delay, networks)
        return gen.term(max_leaves, frozenset())

    return build()


# --------------------------------------------------------------------- programs

def domains() -> st.SearchStrategy[A.Domain]:
    """Port and result value domains: ``lo..hi``, ``{items}`` and ``bool``."""
    rng = st.tuples(st.integers(-5, 5), st.integers(0, 5)).map(
        lambda t: A.RangeDomain(t[0], t[0] + t[1]))
    item = st.one_of(st.integers(-9, 9), identifiers(4), _strings())
    enum = st.lists(item, min_size=1, max_size=4, unique=True).map(
        lambda xs: A.EnumDomain(tuple(xs)))
    return st.one_of(rng, enum, st.just(A.BoolDomain()))


def heads(names: st.SearchStrategy[str] | None = None) -> st.SearchStrategy[A.Head]:
    """``Name[params](ins)(outs)<results>`` with every part optional (and ``(ins)``
    alone)."""
    name_st = names if names is not None else identifiers()
    small = st.lists(identifiers(3), max_size=2).map(tuple)
    results = st.one_of(st.none(), st.lists(
        st.builds(A.ResultSpec, identifiers(3), st.one_of(st.none(), domains())), max_size=2
    ).map(tuple))
    # a head may give only its input list, ``Locate[m](a) <si>`` (outs is then None)
    ports = st.one_of(_port_lists(identifiers(3)),
                      st.lists(identifiers(3), max_size=2).map(lambda xs: (tuple(xs), None)))
    return st.builds(lambda n, pa, pl, r: A.Head(n, pa, pl[0], pl[1], r),
                     name_st, st.one_of(st.none(), small), ports, results)


def _automata() -> st.SearchStrategy[A.AutomatonDecl]:
    state = st.sampled_from(["s0", "s1", "s2"])
    exprs = expressions(max_leaves=3)
    ref = st.builds(A.StateRef, state, st.lists(exprs, max_size=1).map(tuple))
    literal = st.one_of(st.integers(-9, 9).map(A.Num), _strings().map(A.Str))
    action = st.one_of(
        st.builds(A.ReadAction, identifiers(2), identifiers(2)),
        st.builds(lambda p, v: A.ReadAction(p, None, v), identifiers(2), literal),
        st.builds(A.WriteAction, identifiers(2), exprs),
        st.builds(A.SetAction, identifiers(2), exprs),
    )
    actions = st.one_of(st.just((A.TauAction(),)), st.just((A.TickAction(),)),
                        st.lists(action, min_size=1, max_size=3).map(tuple))
    transition = st.builds(
        A.AutoTransition,
        st.builds(A.StatePattern, state, st.lists(identifiers(2), max_size=1).map(tuple)),
        ref, st.one_of(st.none(), exprs), actions)
    item = st.one_of(
        st.builds(A.AutoInitial, ref),
        st.builds(A.AutoFinal, st.sampled_from(["ok", "abort"]),
                  st.lists(state, min_size=1, max_size=2).map(tuple)),
        transition)
    return st.builds(lambda h, items: A.AutomatonDecl(h, tuple(items)),
                     heads(), st.lists(item, max_size=4))


def statements(max_leaves: int = 6) -> st.SearchStrategy[A.Statement]:
    """Any statement: ``port``, ``schema``, definition (``=``), restriction (``==``),
    ``automaton``."""
    port_decl = st.lists(st.builds(A.PortSpec, identifiers(3), st.one_of(st.none(),
                                                                         domains())),
                         min_size=1, max_size=3).map(lambda s: A.PortDecl(tuple(s)))
    definition = st.builds(A.Definition, heads(), terms(max_leaves), st.booleans())
    return st.one_of(port_decl, st.builds(A.SchemaDecl, heads()), definition, _automata())


def programs(max_statements: int = 6, max_leaves: int = 6) -> st.SearchStrategy[A.Program]:
    """Whole programs of :func:`statements` (syntactically valid; names may be
    undefined or duplicated, which is what the checker's tests want)."""
    return st.lists(statements(max_leaves), max_size=max_statements).map(
        lambda ss: A.Program(tuple(ss)))
