"""The abstract syntax of properties: LTL formulas (with Dwyer's patterns) and
mu-calculus formulas, as small frozen dataclasses, and their canonical text.

LTL
    :class:`Atom` (a label such as ``p?1`` or ``q!x``, a state atom ``@ok``, or one of
    the words ``tau tick any true false``), :class:`Unary` (``not always eventually
    next never``, the temporal ones with an optional bound ``[<=N]``), :class:`Binary`
    (``and or -> <-> until unless release``; ``until`` may carry a bound) and
    :class:`Pattern` (a specification pattern with an optional :class:`Scope`).
mu-calculus
    :class:`MuConst`, :class:`MuVar`, :class:`MuNot`, :class:`MuBinary`,
    :class:`Modal` (``[R]F`` and ``<R>F``), :class:`Fixpoint` (``mu X. F``,
    ``nu X. F``); regular formulas :class:`Act`, :class:`RegNot`, :class:`Reg`.

Columns (1-based, in the formula's text) ride along for messages and never take part
in equality.

Examples
--------
>>> f = Unary("always", Binary("->", Atom("label", "grasp?_"), Unary("eventually",
...           Atom("label", "release!_"))))
>>> render(f)
'always (grasp?_ -> eventually release!_)'
>>> render(Binary("until", Atom("word", "true"), Atom("state", "@ok"), bound=3))
'true until[<=3] @ok'
"""

from __future__ import annotations

from dataclasses import dataclass, field

__all__ = [
    "Act",
    "Atom",
    "Binary",
    "Fixpoint",
    "Formula",
    "Modal",
    "MuBinary",
    "MuConst",
    "MuFormula",
    "MuNot",
    "MuVar",
    "Pattern",
    "Reg",
    "RegNot",
    "Regular",
    "Scope",
    "Unary",
    "render",
    "render_mu",
    "split_label",
]

PATTERNS = ("absence", "existence", "universality", "precedence", "response")
#: how many formulas each pattern takes: P, or S then P for precedence, P then S for
#: response
PATTERN_ARITY = {"absence": 1, "existence": 1, "universality": 1, "precedence": 2,
                 "response": 2}


def _col() -> int:
    return field(default=0, compare=False, repr=False, kw_only=True)


@dataclass(frozen=True)
class Atom:
    """``kind`` is ``"label"`` (``text`` such as ``p?1``, ``q!x``, ``c._``), ``"state"``
    (``@ok``, ``@abort``, ``@end``, ``@stuck``) or ``"word"`` (``tau``, ``tick``,
    ``any``, ``true``, ``false``)."""

    kind: str
    text: str
    col: int = _col()


@dataclass(frozen=True)
class Unary:
    op: str  # not | always | eventually | next | never
    arg: Formula
    bound: int | None = None
    col: int = _col()


@dataclass(frozen=True)
class Binary:
    op: str  # and | or | -> | <-> | until | unless | release
    left: Formula
    right: Formula
    bound: int | None = None
    col: int = _col()


@dataclass(frozen=True)
class Scope:
    """``globally``, ``before R``, ``after Q``, ``between Q and R``, ``after Q until R``
    (``kind`` is ``globally before after between after_until``)."""

    kind: str
    first: Formula | None = None
    second: Formula | None = None


@dataclass(frozen=True)
class Pattern:
    name: str
    args: tuple[Formula, ...]
    within: int | None = None
    scope: Scope | None = None
    col: int = _col()


Formula = Atom | Unary | Binary | Pattern


# ------------------------------------------------------------------ mu-calculus

@dataclass(frozen=True)
class Act:
    """An action formula: a label pattern (``p?1``, ``q!_``), ``tau``, ``tick``, ``ok``,
    ``abort`` or ``true`` (every label)."""

    text: str
    col: int = _col()


@dataclass(frozen=True)
class RegNot:
    """``!a``: every label but those ``a`` matches."""

    arg: Act | RegNot


@dataclass(frozen=True)
class Reg:
    """``op`` is ``"."`` (sequence), ``"+"`` (choice) or ``"*"`` (repetition;
    ``right`` is None)."""

    op: str
    left: Regular
    right: Regular | None = None


Regular = Act | RegNot | Reg


@dataclass(frozen=True)
class MuConst:
    value: bool


@dataclass(frozen=True)
class MuVar:
    name: str
    col: int = _col()


@dataclass(frozen=True)
class MuNot:
    arg: MuFormula
    col: int = _col()


@dataclass(frozen=True)
class MuBinary:
    op: str  # && | || | =>
    left: MuFormula
    right: MuFormula


@dataclass(frozen=True)
class Modal:
    """``[R]F`` (``box``: every R-path leads to F) or ``<R>F`` (some R-path does)."""

    box: bool
    reg: Regular
    arg: MuFormula


@dataclass(frozen=True)
class Fixpoint:
    kind: str  # mu | nu
    var: str
    body: MuFormula
    col: int = _col()


MuFormula = MuConst | MuVar | MuNot | MuBinary | Modal | Fixpoint


# ----------------------------------------------------------------------- text

_LTL_LEVEL = {"<->": 1, "->": 2, "or": 3, "and": 4, "until": 5, "unless": 5, "release": 5}


def split_label(text: str) -> tuple[str, str, str]:
    """``"A.x.1"`` -> ``("A.x", ".", "1")``; ``"p?v"`` -> ``("p", "?", "v")``.

    The value is what follows the first ``?`` or ``!``, or else the last ``.`` (a
    connection's name may itself contain dots).

    >>> split_label("p?1"), split_label("c.x"), split_label('q!"a b"')
    (('p', '?', '1'), ('c', '.', 'x'), ('q', '!', '"a b"'))
    """
    for i, ch in enumerate(text):
        if ch in "?!":
            return text[:i], ch, text[i + 1:]
        if ch == '"':
            break
    quoted = text.find('."')
    if quoted >= 0:
        return text[:quoted], ".", text[quoted + 1:]
    head, _, value = text.rpartition(".")
    # a number with a decimal point: the dot before its integral part is the separator
    if value.isdigit() and "." in head:
        whole, _, frac = head.rpartition(".")
        if frac.lstrip("-").isdigit():
            return whole, ".", f"{frac}.{value}"
    return head, ".", value


def _bound(b: int | None) -> str:
    return "" if b is None else f"[<={b}]"


def render(f: Formula, level: int = 0) -> str:
    """The canonical text of an LTL formula (fewest parentheses)."""
    if isinstance(f, Atom):
        return f.text
    if isinstance(f, Unary):
        inner = render(f.arg, 6)
        text = f"{f.op}{_bound(f.bound)} {inner}"
        return text
    if isinstance(f, Binary):
        mine = _LTL_LEVEL[f.op]
        # right-associative: ->, until, unless, release; left: and, or
        right_assoc = f.op in ("->", "until", "unless", "release")
        left = render(f.left, mine + 1 if right_assoc or f.op == "<->" else mine)
        right = render(f.right, mine if right_assoc else mine + 1)
        op = f.op if f.op != "until" else f"until{_bound(f.bound)}"
        text = f"{left} {op} {right}"
        return f"({text})" if mine < level else text
    text = f"{f.name}({', '.join(render(a) for a in f.args)})"
    if f.within is not None:
        text += f" within {f.within}"
    if f.scope is not None:
        s = f.scope
        if s.kind == "globally":
            text += " globally"
        elif s.kind == "between":
            assert s.first is not None and s.second is not None
            text += f" between {render(s.first, 6)} and {render(s.second, 6)}"
        elif s.kind == "after_until":
            assert s.first is not None and s.second is not None
            text += f" after {render(s.first, 6)} until {render(s.second, 6)}"
        else:
            assert s.first is not None
            text += f" {s.kind} {render(s.first, 6)}"
    return f"({text})" if level > 0 else text


def render_regular(r: Regular, level: int = 0) -> str:
    if isinstance(r, Act):
        return r.text
    if isinstance(r, RegNot):
        return "!" + render_regular(r.arg, 3)
    if r.op == "*":
        return render_regular(r.left, 3) + "*"
    mine = 1 if r.op == "+" else 2
    assert r.right is not None
    text = f"{render_regular(r.left, mine)} {r.op} {render_regular(r.right, mine + 1)}"
    return f"({text})" if mine < level else text


_MU_LEVEL = {"=>": 1, "||": 2, "&&": 3}


def render_mu(f: MuFormula, level: int = 0) -> str:
    """The canonical text of a mu-calculus formula (mCRL2's notation)."""
    if isinstance(f, MuConst):
        return "true" if f.value else "false"
    if isinstance(f, MuVar):
        return f.name
    if isinstance(f, MuNot):
        return "!" + render_mu(f.arg, 4)
    if isinstance(f, Modal):
        reg = render_regular(f.reg)
        return (f"[{reg}]" if f.box else f"<{reg}>") + render_mu(f.arg, 4)
    if isinstance(f, Fixpoint):
        text = f"{f.kind} {f.var}. {render_mu(f.body)}"
        return f"({text})" if level > 0 else text
    mine = _MU_LEVEL[f.op]
    right_assoc = f.op == "=>"
    left = render_mu(f.left, mine + 1 if right_assoc else mine)
    right = render_mu(f.right, mine if right_assoc else mine + 1)
    text = f"{left} {f.op} {right}"
    return f"({text})" if mine < level else text
