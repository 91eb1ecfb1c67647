"""The abstract syntax of RS programs: small frozen dataclasses carrying source spans.

Spans never take part in equality (``field(compare=False)``), so a term parsed from
text equals the same term built by hand, and ``parse(print(t)) == t``.

Term nodes
    :class:`Instance` (``Name[args](ins)(outs)<results> as label``), :class:`Primitive`
    (``NULL``, ``IN[p]<v>``, ...), :class:`Compose` (the binary operators ``#``, ``##``,
    ``;``, ``:``, ``::``, ``:;``), :class:`Network` and :class:`Assemblage`.
Expression nodes
    :class:`Num`, :class:`Str`, :class:`Bool`, :class:`Var`, :class:`Unary`,
    :class:`BinOp`, :class:`Call`.
Statements
    :class:`PortDecl`, :class:`SchemaDecl`, :class:`Definition`, :class:`AutomatonDecl`,
    :class:`PropertyDecl`.

Examples
--------
>>> t = Compose(";", Instance("A"), Primitive("NULL"))
>>> t == Compose(";", Instance("A"), Primitive("NULL"))
True
>>> [type(n).__name__ for n in subterms(t)]
['Compose', 'Instance', 'Primitive']
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, field

from ..errors import NO_SPAN, Span

__all__ = [
    "OPERATORS",
    "PRIMITIVES",
    "Action",
    "Arg",
    "Assemblage",
    "AutoFinal",
    "AutoInitial",
    "AutoItem",
    "AutoTransition",
    "AutomatonDecl",
    "BinOp",
    "Bool",
    "BoolDomain",
    "Call",
    "Comment",
    "Compose",
    "Connection",
    "Definition",
    "Domain",
    "EnumDomain",
    "Exposure",
    "Expr",
    "Head",
    "Instance",
    "Network",
    "Num",
    "PortDecl",
    "PortRef",
    "PortSpec",
    "Primitive",
    "Program",
    "PropertyDecl",
    "RangeDomain",
    "ReadAction",
    "ResultSpec",
    "SchemaDecl",
    "SetAction",
    "StatePattern",
    "StateRef",
    "Statement",
    "Str",
    "TauAction",
    "Term",
    "TickAction",
    "Unary",
    "Var",
    "WriteAction",
    "expr_vars",
    "subterms",
]

#: The binary process operators, loosest first (docs/language.md section 6).
OPERATORS = ("#", "##", ";", ":", "::", ":;")

#: Reserved primitive names and the number of bracket arguments each takes
#: (``None``: no brackets at all) and the number of results.
PRIMITIVES: dict[str, tuple[int | None, int]] = {
    "NULL": (None, 0),
    "ABORT": (None, 0),
    "INF": (None, 0),
    "STOP": (None, 0),
    "RAN": (None, 0),
    "IN": (1, 1),
    "OUT": (2, 0),
    "DELAY": (1, 0),
    "EXISTS": (1, 1),
    "LOCATE": (1, 1),
}


def _span() -> Span:
    return field(default=NO_SPAN, compare=False, repr=False, kw_only=True)


# ---------------------------------------------------------------- expressions


@dataclass(frozen=True)
class Num:
    value: int | float
    span: Span = _span()


@dataclass(frozen=True)
class Str:
    value: str
    span: Span = _span()


@dataclass(frozen=True)
class Bool:
    value: bool
    span: Span = _span()


@dataclass(frozen=True)
class Var:
    """A name: a schema parameter, a binding made by ``<...>``, or a constant."""

    name: str
    span: Span = _span()


@dataclass(frozen=True)
class Unary:
    op: str  # "-", "+", "not"
    operand: Expr
    span: Span = _span()


@dataclass(frozen=True)
class BinOp:
    op: str  # + - * / % ^ < <= > >= == != and or
    left: Expr
    right: Expr
    span: Span = _span()


@dataclass(frozen=True)
class Call:
    func: str
    args: tuple[Expr, ...]
    span: Span = _span()


Expr = Num | Str | Bool | Var | Unary | BinOp | Call


def expr_vars(e: Expr) -> Iterator[Var]:
    """Every :class:`Var` occurring in ``e``, left to right."""
    if isinstance(e, Var):
        yield e
    elif isinstance(e, Unary):
        yield from expr_vars(e.operand)
    elif isinstance(e, BinOp):
        yield from expr_vars(e.left)
        yield from expr_vars(e.right)
    elif isinstance(e, Call):
        for a in e.args:
            yield from expr_vars(a)


# ---------------------------------------------------------------------- terms


@dataclass(frozen=True)
class Arg:
    """An instance argument: positional (``name is None``) or ``name = value``."""

    name: str | None
    value: Expr
    span: Span = _span()


@dataclass(frozen=True)
class Instance:
    """``Name[args](ins)(outs)<results> as label``: an SI of a schema."""

    name: str
    args: tuple[Arg, ...] = ()
    ins: tuple[str, ...] | None = None  # None: no port lists written
    outs: tuple[str, ...] | None = None
    results: tuple[str, ...] = ()
    label: str | None = None
    span: Span = _span()

    @property
    def ref_name(self) -> str:
        """The name by which ``connect``/``expose`` refer to this component."""
        return self.label or self.name


@dataclass(frozen=True)
class Primitive:
    """A primitive process (``NULL``, ``IN[p]<v>``, ``DELAY[t]``...; docs/semantics.md)."""

    name: str
    args: tuple[Expr, ...] = ()
    results: tuple[str, ...] = ()
    label: str | None = None
    span: Span = _span()

    @property
    def ref_name(self) -> str:
        return self.label or self.name


@dataclass(frozen=True)
class Compose:
    """``left op right`` for one of :data:`OPERATORS`."""

    op: str
    left: Term
    right: Term
    span: Span = _span()


@dataclass(frozen=True)
class PortRef:
    component: str
    port: str
    span: Span = _span()


@dataclass(frozen=True)
class Connection:
    """``source -> target``: an output port of one component to an input of another."""

    source: PortRef
    target: PortRef
    span: Span = _span()


@dataclass(frozen=True)
class Exposure:
    """``ref as name`` in an ``expose`` block."""

    ref: PortRef
    name: str
    span: Span = _span()


@dataclass(frozen=True)
class Network:
    """``(T1, ..., Tn) connect {...}``: concurrency without hiding.

    ``connect`` is ``None`` when no ``connect`` block is written (connection by name).
    """

    components: tuple[Term, ...]
    connect: tuple[Connection, ...] | None = None
    span: Span = _span()


@dataclass(frozen=True)
class Assemblage:
    """``[T1, ..., Tn] connect {...} expose {...}``: concurrency with hiding."""

    components: tuple[Term, ...]
    connect: tuple[Connection, ...] | None = None
    expose: tuple[Exposure, ...] | None = None
    span: Span = _span()


Term = Instance | Primitive | Compose | Network | Assemblage


def subterms(t: Term) -> Iterator[Term]:
    """``t`` and every term inside it, in pre-order."""
    stack: list[Term] = [t]
    while stack:
        node = stack.pop()
        yield node
        if isinstance(node, Compose):
            stack.append(node.right)
            stack.append(node.left)
        elif isinstance(node, Network | Assemblage):
            stack.extend(reversed(node.components))


# ---------------------------------------------------------------- declarations


@dataclass(frozen=True)
class RangeDomain:
    """``lo..hi``: the integers from lo to hi inclusive."""

    lo: int
    hi: int
    span: Span = _span()

    def values(self) -> tuple[int, ...]:
        return tuple(range(self.lo, self.hi + 1))


@dataclass(frozen=True)
class EnumDomain:
    """``{red, green, 3}``: names (kept as strings) and numbers."""

    items: tuple[int | str, ...]
    span: Span = _span()

    def values(self) -> tuple[int | str, ...]:
        return self.items


@dataclass(frozen=True)
class BoolDomain:
    """``bool``: the values false and true."""

    span: Span = _span()

    def values(self) -> tuple[bool, ...]:
        return (False, True)


Domain = RangeDomain | EnumDomain | BoolDomain


@dataclass(frozen=True)
class PortSpec:
    name: str
    domain: Domain | None = None
    span: Span = _span()


@dataclass(frozen=True)
class PortDecl:
    """``port a, b: 0..3, flag: bool``: a name without a domain takes the next domain
    written after it in the same declaration (``a`` above is ``0..3``); trailing names
    with no domain after them get the default ``{0, 1}``."""

    specs: tuple[PortSpec, ...]
    span: Span = _span()


@dataclass(frozen=True)
class ResultSpec:
    """A declared result ``<v>`` of a schema, optionally with a domain ``<v: 0..3>``."""

    name: str
    domain: Domain | None = None
    span: Span = _span()


@dataclass(frozen=True)
class Head:
    """``Name[params](ins)(outs)<results>``: the left side of a declaration."""

    name: str
    params: tuple[str, ...] | None = None  # None: no brackets written
    ins: tuple[str, ...] | None = None  # None: no port lists written
    outs: tuple[str, ...] | None = None
    results: tuple[ResultSpec, ...] | None = None  # None: no <...> written
    span: Span = _span()

    @property
    def param_names(self) -> tuple[str, ...]:
        return self.params or ()

    @property
    def result_names(self) -> tuple[str, ...]:
        return tuple(r.name for r in self.results or ())


@dataclass(frozen=True)
class SchemaDecl:
    """``schema Head``: a basic schema whose inside is not given in RS."""

    head: Head
    span: Span = _span()


@dataclass(frozen=True)
class Definition:
    """``Head = term`` (a defined schema) or ``Head == term`` (a restriction: a new
    schema identity, the paper's (17))."""

    head: Head
    body: Term
    restriction: bool = False
    span: Span = _span()


@dataclass(frozen=True)
class StatePattern:
    """``s`` or ``s[x, y]`` on the left of an automaton transition (binds x, y)."""

    name: str
    params: tuple[str, ...] = ()
    span: Span = _span()


@dataclass(frozen=True)
class StateRef:
    """``s`` or ``s[expr, ...]``: a concrete automaton state."""

    name: str
    args: tuple[Expr, ...] = ()
    span: Span = _span()


@dataclass(frozen=True)
class ReadAction:
    """``p?x`` (take the value in input slot p, name it x) or ``p?3`` (only value 3)."""

    port: str
    var: str | None = None
    value: Expr | None = None
    span: Span = _span()


@dataclass(frozen=True)
class WriteAction:
    """``q!expr``: fill the empty output slot q."""

    port: str
    value: Expr
    span: Span = _span()


@dataclass(frozen=True)
class SetAction:
    """``r := expr``: set result r (results survive a kill)."""

    name: str
    value: Expr
    span: Span = _span()


@dataclass(frozen=True)
class TickAction:
    """``tick``: the transition is taken when time passes."""

    span: Span = _span()


@dataclass(frozen=True)
class TauAction:
    """``tau``: an internal step (also the meaning of an empty action list)."""

    span: Span = _span()


Action = ReadAction | WriteAction | SetAction | TickAction | TauAction


@dataclass(frozen=True)
class AutoInitial:
    state: StateRef
    span: Span = _span()


@dataclass(frozen=True)
class AutoFinal:
    """``ok s1, s2`` or ``abort s3``: end states (every parameter value of the name)."""

    kind: str  # "ok" | "abort"
    states: tuple[str, ...]
    span: Span = _span()


@dataclass(frozen=True)
class AutoTransition:
    """``src -> dst when guard : actions``."""

    source: StatePattern
    target: StateRef
    guard: Expr | None = None
    actions: tuple[Action, ...] = ()
    span: Span = _span()


AutoItem = AutoInitial | AutoFinal | AutoTransition


@dataclass(frozen=True)
class AutomatonDecl:
    """``automaton Head { items }``: a basic schema given by its port automaton."""

    head: Head
    items: tuple[AutoItem, ...]
    span: Span = _span()


@dataclass(frozen=True)
class PropertyDecl:
    """``property Name = Plan |= formula``: a requirement on definition ``Plan``, in
    LTL (``logic="ltl"``) or, written ``|=mu``, in the mu-calculus (``"mu"``).  The
    formula is kept as text (the property language is ``verify/grammar.lark``);
    ``formula_span`` says where it starts."""

    name: str
    plan: str
    formula: str
    logic: str = "ltl"
    span: Span = _span()
    formula_span: Span = _span()


Statement = PortDecl | SchemaDecl | Definition | AutomatonDecl | PropertyDecl


@dataclass(frozen=True)
class Comment:
    """A ``//`` comment (text without the slashes), kept so ``rs fmt`` loses nothing."""

    line: int
    text: str
    own_line: bool = True


@dataclass(frozen=True)
class Program:
    """A parsed file: statements in order, plus comments and blank lines for ``rs fmt``."""

    statements: tuple[Statement, ...]
    comments: tuple[Comment, ...] = field(default=(), compare=False)
    file: str = field(default="<input>", compare=False)
    blank_lines: frozenset[int] = field(default=frozenset(), compare=False)
