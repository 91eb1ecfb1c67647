"""Modal formulas that explain inequivalence: syntax, printing, parsing, evaluation.

Two logics share one syntax:

* Hennessy–Milner logic for strong bisimulation: ``<a>F`` holds in ``s`` when some
  ``a``-move of ``s`` leads to a state satisfying ``F``;
* the branching logic of De Nicola & Vaandrager for branching bisimulation:
  ``(G)<<a>>F`` holds in ``s`` when there is a path ``s = s0 -tau-> ... -tau-> sk``
  with ``G`` true in every ``si`` and either ``sk -a-> t`` with ``F`` true in ``t``, or
  ``a`` is ``tau`` and ``F`` is true in ``sk`` (so ``<<tau>>`` may stay put);
  ``<<a>>F`` abbreviates ``(true)<<a>>F``.

Besides: ``true``, ``false``, ``F & G``, ``not F`` and the status atoms ``running``,
``ok``, ``abort`` and ``ended`` (ok or abort).  Labels are written bare, or in double
quotes with backslash escapes when they contain special characters.

Examples
--------
>>> from robotschemas.semantics.lts import LTS, OK
>>> lts = LTS.from_edges(3, [(0, "tau", 1), (1, "a", 2)], status=[0, 0, OK])
>>> f = parse_formula("<<a>>ok & not <a>true")
>>> render(f)
'<<a>>ok & not <a>true'
>>> satisfied(f, lts).tolist()
[True, False, False]
"""

from __future__ import annotations

import json
from dataclasses import dataclass

import numpy as np

from robotschemas.equivalence._common import BoolArray, csr, gather_ranges, members, quote_label
from robotschemas.semantics.lts import ABORT, LTS, OK, RUNNING, TAU

from ..errors import RSError, RSTypeError, RSValueError

__all__ = [
    "TRUE",
    "And",
    "Atom",
    "Diamond",
    "Formula",
    "FormulaSyntaxError",
    "Not",
    "Until",
    "parse_formula",
    "render",
    "satisfied",
]


@dataclass(frozen=True, eq=False)
class Atom:
    name: str


@dataclass(frozen=True, eq=False)
class Not:
    arg: Formula


@dataclass(frozen=True, eq=False)
class And:
    args: tuple[Formula, ...]


@dataclass(frozen=True, eq=False)
class Diamond:
    label: str
    arg: Formula


@dataclass(frozen=True, eq=False)
class Until:
    guard: Formula
    label: str
    arg: Formula


Formula = Atom | Not | And | Diamond | Until
TRUE = And(())


def is_true(f: Formula) -> bool:
    return isinstance(f, And) and not f.args


def render(f: Formula) -> str:
    """The text of a formula (parsed back by :func:`parse_formula`)."""
    if isinstance(f, And):
        if not f.args:
            return "true"
        return " & ".join(_unary(a) for a in f.args)
    return _unary(f)


def _unary(f: Formula) -> str:
    if isinstance(f, Atom):
        return f.name
    if isinstance(f, Not):
        return "false" if is_true(f.arg) else "not " + _unary(f.arg)
    if isinstance(f, And):
        return render(f) if len(f.args) <= 1 else f"({render(f)})"
    if isinstance(f, Diamond):
        return f"<{quote_label(f.label)}>{_unary(f.arg)}"
    guard = "" if is_true(f.guard) else f"({render(f.guard)})"
    return f"{guard}<<{quote_label(f.label)}>>{_unary(f.arg)}"


class FormulaSyntaxError(RSError, ValueError):
    """A formula text that does not parse; ``position`` is the offending offset."""

    def __init__(self, text: str, position: int, message: str) -> None:
        super().__init__(f"formula {text!r}, position {position}: {message}")
        self.position = position


_ATOMS = ("running", "ok", "abort", "ended")


class _Parser:
    def __init__(self, text: str) -> None:
        self.text = text
        self.i = 0

    def fail(self, message: str) -> FormulaSyntaxError:
        return FormulaSyntaxError(self.text, self.i, message)

    def skip(self) -> None:
        while self.i < len(self.text) and self.text[self.i].isspace():
            self.i += 1

    def peek(self, s: str) -> bool:
        self.skip()
        return self.text.startswith(s, self.i)

    def expect(self, s: str) -> None:
        if not self.peek(s):
            raise self.fail(f"expected {s!r}")
        self.i += len(s)

    def conj(self) -> Formula:
        parts = [self.unary()]
        while self.peek("&"):
            self.i += 1
            parts.append(self.unary())
        return parts[0] if len(parts) == 1 else And(tuple(parts))

    def label(self, close: str) -> str:
        self.skip()
        if self.peek('"'):
            j = self.i + 1
            while j < len(self.text) and self.text[j] != '"':
                j += 2 if self.text[j] == "\\" else 1
            if j >= len(self.text):
                raise self.fail("unterminated label")
            text = str(json.loads(self.text[self.i : j + 1]))
            self.i = j + 1
        else:
            j = self.text.find(">", self.i)
            if j <= self.i:
                raise self.fail("expected a label")
            text = self.text[self.i : j].strip()
            self.i = j
        self.expect(close)
        return text

    def unary(self) -> Formula:
        self.skip()
        if self.peek("<<"):
            self.i += 2
            lab = self.label(">>")
            return Until(TRUE, lab, self.unary())
        if self.peek("<"):
            self.i += 1
            lab = self.label(">")
            return Diamond(lab, self.unary())
        if self.peek("("):
            self.i += 1
            inner = self.conj()
            self.expect(")")
            if self.peek("<<"):
                self.i += 2
                lab = self.label(">>")
                return Until(inner, lab, self.unary())
            return inner
        j = self.i
        while j < len(self.text) and (self.text[j].isalnum() or self.text[j] == "_"):
            j += 1
        word = self.text[self.i : j]
        if word == "not":
            self.i = j
            return Not(self.unary())
        if word == "true":
            self.i = j
            return TRUE
        if word == "false":
            self.i = j
            return Not(TRUE)
        if word in _ATOMS:
            self.i = j
            return Atom(word)
        raise self.fail("expected a formula")


def parse_formula(text: str) -> Formula:
    """Parse formula text as printed by :func:`render`.

    Examples
    --------
    >>> render(parse_formula('(not ok)<<"x y">>(<a>true & abort)'))
    '(not ok)<<"x y">>(<a>true & abort)'
    """
    if not isinstance(text, str):
        raise RSTypeError(f"text must be a str, not {type(text).__name__}")
    p = _Parser(text)
    f = p.conj()
    p.skip()
    if p.i != len(text):
        raise p.fail("unexpected text")
    return f


def satisfied(f: Formula, lts: LTS) -> BoolArray:
    """The states of ``lts`` that satisfy ``f`` (one bool per state)."""
    return _Evaluator(lts).sat(f)


class _Evaluator:
    def __init__(self, lts: LTS) -> None:
        self.lts = lts
        self.memo: dict[int, BoolArray] = {}
        self.keep: list[Formula] = []
        tau = lts.label_id(TAU)
        is_tau = lts.lab == tau
        self.t_src, self.t_dst = lts.src[is_tau], lts.dst[is_tau]
        order, self.r_off = csr(self.t_dst, lts.num_states)
        self.r_src = self.t_src[order]

    def sat(self, f: Formula) -> BoolArray:
        stack: list[Formula] = [f]
        while stack:
            g = stack[-1]
            if id(g) in self.memo:
                stack.pop()
                continue
            kids = _children(g)
            todo = [k for k in kids if id(k) not in self.memo]
            if todo:
                stack.extend(todo)
                continue
            self.memo[id(g)] = self._eval(g)
            self.keep.append(g)  # keep ids valid
            stack.pop()
        return self.memo[id(f)]

    def _eval(self, f: Formula) -> BoolArray:
        lts, n = self.lts, self.lts.num_states
        if isinstance(f, Atom):
            st = lts.status
            table = {
                "running": st == RUNNING,
                "ok": st == OK,
                "abort": st == ABORT,
                "ended": st != RUNNING,
            }
            if f.name not in table:
                raise RSValueError(f"unknown atom {f.name!r}")
            return np.asarray(table[f.name], dtype=np.bool_)
        if isinstance(f, Not):
            return ~self.memo[id(f.arg)]
        if isinstance(f, And):
            out = np.ones(n, dtype=np.bool_)
            for part in f.args:
                out &= self.memo[id(part)]
            return out
        target = self.memo[id(f.arg)]
        a = lts.label_id(f.label)
        step = np.zeros(n, dtype=np.bool_)
        if a >= 0:
            hit = (lts.lab == a) & target[lts.dst]
            step[lts.src[hit]] = True
        if isinstance(f, Diamond):
            return step
        guard = self.memo[id(f.guard)]
        if f.label == TAU:
            step |= target
        out = step & guard
        frontier = np.flatnonzero(out)
        while frontier.size:
            pos, _ = gather_ranges(
                self.r_off[frontier], self.r_off[frontier + 1] - self.r_off[frontier]
            )
            pre = members(self.r_src[pos], n)
            frontier = pre[guard[pre] & ~out[pre]]
            out[frontier] = True
        return out


def _children(f: Formula) -> tuple[Formula, ...]:
    if isinstance(f, Atom):
        return ()
    if isinstance(f, Not):
        return (f.arg,)
    if isinstance(f, And):
        return f.args
    if isinstance(f, Diamond):
        return (f.arg,)
    return (f.guard, f.arg)


def size(f: Formula) -> int:
    """Number of distinct nodes of a formula (as a shared graph)."""
    seen: set[int] = set()
    stack = [f]
    while stack:
        g = stack.pop()
        if id(g) not in seen:
            seen.add(id(g))
            stack.extend(_children(g))
    return len(seen)
