"""From a parsed LTL property to the formula the checker works with.

Three steps, each documented in docs/properties.md:

1. patterns are expanded (:mod:`.patterns`);
2. value variables are bound at their trigger (:mod:`.variables`);
3. the formula goes to negation normal form over a hash-consed table
   (:class:`Core`), with ``next``, ``until`` (U) and ``release`` (R) as the only
   temporal operators.  Time bounds unfold into ticks:

   * ``eventually[<=N] F``: F holds before more than N ticks have passed, and the run
     does not end (or get stuck for good) before;
   * ``always[<=N] F``: F holds at every position before more than N ticks have passed;
   * ``F until[<=N] G``: G holds before more than N ticks, F until then.

   A run that stops ticking but goes on for ever (a zero-time cycle) satisfies the
   bounded ``eventually`` and ``until`` vacuously, which is why ``rs verify`` reports
   such cycles.

An *atom* is a state atom (``@ok``, ``@abort``, ``@end``, ``@stuck``) or an action atom
matching the label of the step taken from the position (``p?1``, the prefix ``p?`` for
``p?_``, ``tau``, ``tick``, ``any``).  The step that continues a run which has ended
matches no action atom, not even ``any``.

Examples
--------
>>> from .parse import parse_ltl
>>> c = Core()
>>> f = c.translate(parse_ltl("always (a?_ -> eventually b!_)"))
>>> c.show(f)
'(false R ((true U b!) | !a?))'
>>> c.is_safety(f), c.is_safety(c.translate(parse_ltl("always[<=2] not @end")))
(False, True)
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Mapping

from ..errors import RSSyntaxError, Span
from ..expressions import Value, format_value
from . import formula as F
from .patterns import expand
from .variables import FORMULA, bind_variables, label_value

__all__ = ["ACTION_WORDS", "FORMULA", "STATE_ATOMS", "Core"]

STATE_ATOMS = ("@ok", "@abort", "@end", "@stuck")
ACTION_WORDS = ("tau", "tick", "any")

Node = tuple[object, ...]  # ("T",) ("F",) ("L", atom, positive) ("&"|"|"|"U"|"R", a, b) ("X", a)


# ------------------------------------------------------------------ the table

class Core:
    """Formulas in negation normal form, hash-consed: a formula is an ``int``.

    ``atoms`` lists the atoms in order of first use: ``("state", "@ok")``,
    ``("label", "p?1")``, ``("prefix", "p?")``, ``("word", "tau")``...
    """

    def __init__(self, constants: Mapping[str, Value] | None = None,
                 domain: Callable[[str], tuple[Value, ...]] | None = None) -> None:
        self.nodes: list[Node] = []
        self._index: dict[Node, int] = {}
        self._neg: dict[int, int] = {}
        self.atoms: list[tuple[str, str]] = []
        self._atom_ids: dict[tuple[str, str], int] = {}
        self.constants: Mapping[str, Value] = constants or {}
        self.domain = domain or (lambda port: (0, 1))
        self.true = self._make(("T",))
        self.false = self._make(("F",))
        self._bounded: dict[tuple[str, int, int, int], int] = {}
        self._consistent: dict[tuple[int, int], bool] = {}

    # ----------------------------------------------------------- building
    def _make(self, node: Node) -> int:
        found = self._index.get(node)
        if found is None:
            found = self._index[node] = len(self.nodes)
            self.nodes.append(node)
        return found

    def atom(self, kind: str, text: str) -> int:
        key = (kind, text)
        found = self._atom_ids.get(key)
        if found is None:
            found = self._atom_ids[key] = len(self.atoms)
            self.atoms.append(key)
        return found

    def lit(self, atom: int, positive: bool = True) -> int:
        return self._make(("L", atom, positive))

    def conj(self, a: int, b: int) -> int:
        if a == self.false or b == self.false:
            return self.false
        if a == self.true or a == b:
            return b
        if b == self.true:
            return a
        if self.neg(a) == b:
            return self.false
        return self._make(("&", min(a, b), max(a, b)))

    def disj(self, a: int, b: int) -> int:
        if a == self.true or b == self.true:
            return self.true
        if a == self.false or a == b:
            return b
        if b == self.false:
            return a
        if self.neg(a) == b:
            return self.true
        return self._make(("|", min(a, b), max(a, b)))

    def next(self, a: int) -> int:
        if a in (self.true, self.false):
            return a
        return self._make(("X", a))

    def until(self, a: int, b: int) -> int:
        if b in (self.true, self.false) or a == self.false or a == b:
            return b
        return self._make(("U", a, b))

    def release(self, a: int, b: int) -> int:
        if b in (self.true, self.false) or a == self.true or a == b:
            return b
        return self._make(("R", a, b))

    def unless(self, a: int, b: int) -> int:
        """``a unless b`` (weak until): ``(not a or b) R (a or b)``, which is ``b R (a or
        b)``; written so, its negation ``(a and not b) U (not a and not b)`` can put
        off its until only where ``a`` holds, which keeps the automaton small."""
        return self.release(self.disj(self.neg(a), b), self.disj(a, b))

    def neg(self, f: int) -> int:
        """The negation of ``f``, in negation normal form."""
        found = self._neg.get(f)
        if found is not None:
            return found
        node = self.nodes[f]
        op = node[0]
        if op == "T":
            out = self.false
        elif op == "F":
            out = self.true
        elif op == "L":
            out = self._make(("L", node[1], not node[2]))
        elif op == "X":
            out = self._make(("X", self.neg(int(node[1]))))  # type: ignore[call-overload]
        else:
            a = self.neg(int(node[1]))  # type: ignore[call-overload]
            b = self.neg(int(node[2]))  # type: ignore[call-overload]
            dual = {"&": "|", "|": "&", "U": "R", "R": "U"}[str(op)]
            out = self._make((dual, min(a, b), max(a, b)) if dual in "&|" else (dual, a, b))
        self._neg[f] = out
        self._neg[out] = f
        return out

    # ---------------------------------------------------------- questions
    def consistent(self, pos: int, neg: int) -> bool:
        """Whether some letter makes every atom of ``pos`` true and every atom of ``neg``
        false (bit masks over ``atoms``): a position has one status and the step from
        it one label.  Conservative: True when unsure."""
        key = (pos, neg)
        found = self._consistent.get(key)
        if found is None:
            found = self._consistent[key] = self._check_letter(pos, neg)
        return found

    def _check_letter(self, pos: int, neg: int) -> bool:
        on = [self.atoms[i] for i in range(len(self.atoms)) if pos >> i & 1]
        off = [self.atoms[i] for i in range(len(self.atoms)) if neg >> i & 1]
        states = {t for k, t in on if k == "state"}
        not_states = {t for k, t in off if k == "state"}
        if {"@ok", "@abort"} <= states or (
                "@stuck" in states and states & {"@ok", "@abort", "@end"}):
            return False
        if states & {"@ok", "@abort"} and "@end" in not_states:
            return False
        if "@end" in states and {"@ok", "@abort"} <= not_states:
            return False
        acts = [(k, t) for k, t in on if k != "state" and (k, t) != ("word", "any")]
        if not acts:
            return True
        if ("word", "any") in off:
            return False
        exact = {t for k, t in acts if k in ("label", "word")}
        if len(exact) > 1:
            return False
        prefixes = [t for k, t in acts if k == "prefix"]
        if exact:
            (label,) = exact
            if not all(label.startswith(p) for p in prefixes):
                return False
            return not any((k in ("label", "word") and t == label) or
                           (k == "prefix" and label.startswith(t)) for k, t in off)
        longest = max(prefixes, key=len)
        return all(longest.startswith(p) for p in prefixes) and not any(
            k == "prefix" and longest.startswith(t) for k, t in off)

    def subformulas(self, f: int) -> Iterator[int]:
        """Every subformula of ``f`` (``f`` included), each once."""
        seen: set[int] = set()
        todo = [f]
        while todo:
            g = todo.pop()
            if g in seen:
                continue
            seen.add(g)
            yield g
            node = self.nodes[g]
            if node[0] in ("&", "|", "U", "R"):
                todo += [int(node[1]), int(node[2])]  # type: ignore[call-overload]
            elif node[0] == "X":
                todo.append(int(node[1]))  # type: ignore[call-overload]

    def is_safety(self, f: int) -> bool:
        """Whether every violation of ``f`` is finite: ``f`` has no U (syntactically)."""
        return all(self.nodes[g][0] != "U" for g in self.subformulas(f))

    def show(self, f: int, atom: Callable[[int], str] | None = None,
             ops: Mapping[str, str] | None = None) -> str:
        """A compact text of ``f`` (for tests and debugging); ``atom`` writes an atom
        (default: its text), ``ops`` the operators ``& | U R X`` (default: as is), so
        that another tool's syntax can be written (``bench/_promela_ltl.py``)."""
        node = self.nodes[f]
        op = str(node[0])
        if op == "T":
            return "true"
        if op == "F":
            return "false"
        if op == "L":
            i = int(node[1])  # type: ignore[call-overload]
            text = atom(i) if atom is not None else self.atoms[i][1]
            return text if node[2] else "!" + text
        sym = (ops or {}).get(op, op)
        if op == "X":
            return f"{sym} {self.show(int(node[1]), atom, ops)}"  # type: ignore[call-overload]
        a = self.show(int(node[1]), atom, ops)  # type: ignore[call-overload]
        b = self.show(int(node[2]), atom, ops)  # type: ignore[call-overload]
        return f"({a} {sym} {b})"

    # -------------------------------------------------------- translation
    def translate(self, f: F.Formula, where: Span = FORMULA) -> int:
        """The NNF of property ``f`` (patterns expanded, variables bound)."""
        g = bind_variables(expand(f), self.constants, self.domain, where)
        return self._core(g, where)

    def _core(self, f: F.Formula, where: Span) -> int:
        if isinstance(f, F.Atom):
            return self._atom(f, where)
        if isinstance(f, F.Unary):
            a = self._core(f.arg, where)
            if f.op == "not":
                return self.neg(a)
            if f.op == "next":
                return self.next(a)
            if f.op == "never":
                return self.release(self.false, self.neg(a))
            if f.op == "always":
                return self.release(self.false, a) if f.bound is None else \
                    self._bounded_op("always", a, self.true, f.bound)
            return self.until(self.true, a) if f.bound is None else \
                self._bounded_op("eventually", self.true, a, f.bound)
        assert isinstance(f, F.Binary)
        a, b = self._core(f.left, where), self._core(f.right, where)
        if f.op == "and":
            return self.conj(a, b)
        if f.op == "or":
            return self.disj(a, b)
        if f.op == "->":
            return self.disj(self.neg(a), b)
        if f.op == "<->":
            return self.disj(self.conj(a, b), self.conj(self.neg(a), self.neg(b)))
        if f.op == "until":
            return self.until(a, b) if f.bound is None else \
                self._bounded_op("until", a, b, f.bound)
        if f.op == "unless":
            return self.unless(a, b)
        return self.release(a, b)

    def _atom(self, f: F.Atom, where: Span) -> int:
        if f.kind == "state":
            return self.lit(self.atom("state", f.text))
        if f.kind == "word":
            if f.text == "true":
                return self.true
            if f.text == "false":
                return self.false
            return self.lit(self.atom("word", f.text))
        port, sep, text = F.split_label(f.text)
        if text == "_":
            return self.lit(self.atom("prefix", port + sep))
        value = label_value(text, self.constants)
        if value is None:  # bind_variables replaced every variable
            raise RSSyntaxError(f"'{text}' is not a value", Span(
                where.file, where.line, where.col + f.col - 1, where.line,
                where.col + f.col - 1 + len(f.text)))
        return self.lit(self.atom("label", f"{port}{sep}{format_value(value)}"))

    def _bounded_op(self, kind: str, a: int, b: int, bound: int) -> int:
        """``always[<=N] a``, ``eventually[<=N] b``, ``a until[<=N] b`` (module doc),
        built from N = -1 upwards so that the table shares every level."""
        tick = self.lit(self.atom("word", "tick"))
        no_tick = self.neg(tick)
        step = self.lit(self.atom("word", "any"))  # the run has not ended here
        key = (kind, a, b, bound)
        found = self._bounded.get(key)
        if found is not None:
            return found
        level = self.true if kind == "always" else self.false
        for n in range(bound + 1):
            later = self.next(level)
            if kind == "always":
                level = self.unless(self.conj(a, no_tick),
                                    self.conj(self.conj(a, tick), later))
            elif kind == "eventually":
                level = self.unless(self.conj(no_tick, step),
                                    self.disj(b, self.conj(tick, later)))
            else:
                level = self.unless(self.conj(self.conj(a, no_tick), step),
                                    self.disj(b, self.conj(self.conj(a, tick), later)))
            self._bounded[(kind, a, b, n)] = level
        return level
