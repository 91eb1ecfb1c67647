"""The alternation-free modal mu-calculus with regular modalities, evaluated globally.

A formula (mCRL2's notation, :func:`~.parse.parse_mu`) is evaluated on the LTS as
``rs lts --aut`` writes it: an ended state keeps a self-loop labelled ``ok`` or
``abort``, so ``ok`` and ``abort`` are labels here; a stuck state (untimed) has no
transition.  The evaluation is *global*: the LTS is explored completely, minimised
modulo strong bisimulation (which preserves every mu-calculus formula), and the
formula's fixpoints are computed over the minimised states as boolean arrays, from
the inside out; ``holds`` is its value in the initial state.

Regular modalities become fixpoints: ``<R1.R2>F = <R1><R2>F``, ``<R1+R2>F =
<R1>F || <R2>F``, ``<R*>F = mu Y. F || <R>Y``, ``[R*]F = nu Y. F && [R]Y``, and the
duals.  Negation is pushed to the atoms (a fixpoint variable may not occur under an
odd number of negations), and a formula whose fixpoints alternate (a ``nu`` inside a
``mu`` that uses the ``mu``'s variable, or the reverse) is refused.

Examples
--------
>>> from robotschemas.semantics.lts import LTS, OK
>>> from .parse import parse_mu
>>> lts = LTS.from_edges(3, [(0, "a?1", 1), (1, "tau", 2)], status=[0, 0, OK])
>>> holds_at_initial(parse_mu("<true*.ok>true"), lts)
True
>>> holds_at_initial(parse_mu("[true*]<true>true"), lts)   # no deadlock: 2 loops on ok
True
>>> holds_at_initial(parse_mu("mu X. <tau>true || <a?_>X"), lts)
True
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import numpy.typing as npt

from ..errors import RSError
from ..expressions import Value, format_value
from ..semantics.lts import ABORT, LTS, OK
from . import formula as F
from .variables import label_value

__all__ = ["MuError", "evaluate", "holds_at_initial", "with_end_loops"]

BoolArray = npt.NDArray[np.bool_]
#: internal form: ("T",) ("F",) ("var", X) ("and"|"or", a, b) ("dia"|"box", labels, f)
#: ("mu"|"nu", X, f); labels is a function from a label text to whether it matches
Node = tuple[object, ...]


class MuError(RSError):
    """A mu-calculus formula this evaluator does not accept (with the reason)."""


def with_end_loops(lts: LTS) -> LTS:
    """``lts`` with a self-loop ``ok`` or ``abort`` on every ended state."""
    edges = list(lts.transitions())
    for s in range(lts.num_states):
        st = int(lts.status[s])
        if st == OK:
            edges.append((s, "ok", s))
        elif st == ABORT:
            edges.append((s, "abort", s))
    return LTS.from_edges(lts.num_states, edges, status=[int(x) for x in lts.status],
                          initial=lts.initial, complete=lts.complete,
                          labels=lts.labels)


def _matcher(act: F.Act | F.RegNot, constants: dict[str, Value]) -> Callable[[str], bool]:
    if isinstance(act, F.RegNot):
        inner = _matcher(act.arg, constants)
        return lambda text: not inner(text)
    text = act.text
    if text == "true":
        return lambda label: True
    if text in ("tau", "tick", "ok", "abort"):
        return lambda label: label == text
    port, sep, value = F.split_label(text)
    if value == "_":
        prefix = port + sep
        return lambda label: label.startswith(prefix)
    v = label_value(value, constants)
    want = f"{port}{sep}{format_value(v) if v is not None else value}"
    return lambda label: label == want


def _translate(f: F.MuFormula, positive: bool, bound: dict[str, bool],
               constants: dict[str, Value], fresh: list[int]) -> Node:
    """Regular modalities to fixpoints, negation to the atoms (module doc)."""
    if isinstance(f, F.MuConst):
        return ("T",) if f.value == positive else ("F",)
    if isinstance(f, F.MuVar):
        if f.name not in bound:
            raise MuError(f"the variable {f.name} is not bound by mu or nu")
        if bound[f.name] != positive:
            raise MuError(f"the variable {f.name} occurs under a negation")
        return ("var", f.name)
    if isinstance(f, F.MuNot):
        return _translate(f.arg, not positive, bound, constants, fresh)
    if isinstance(f, F.MuBinary):
        if f.op == "=>":
            left = _translate(f.left, not positive, bound, constants, fresh)
            right = _translate(f.right, positive, bound, constants, fresh)
            return ("or" if positive else "and", left, right)
        a = _translate(f.left, positive, bound, constants, fresh)
        b = _translate(f.right, positive, bound, constants, fresh)
        conj = (f.op == "&&") == positive
        return ("and" if conj else "or", a, b)
    if isinstance(f, F.Fixpoint):
        kind = f.kind if positive else ("nu" if f.kind == "mu" else "mu")
        inner = dict(bound)
        inner[f.var] = positive
        return (kind, f.var, _translate(f.body, positive, inner, constants, fresh))
    box = f.box == positive  # a negated box is a diamond of the negation
    body = _translate(f.arg, positive, bound, constants, fresh)
    return _modal(box, f.reg, body, constants, fresh)


def _modal(box: bool, reg: F.Regular, body: Node, constants: dict[str, Value],
           fresh: list[int]) -> Node:
    if isinstance(reg, F.Act | F.RegNot):
        return ("box" if box else "dia", _matcher(reg, constants), body)
    assert isinstance(reg, F.Reg)
    if reg.op == ".":
        assert reg.right is not None
        return _modal(box, reg.left, _modal(box, reg.right, body, constants, fresh),
                      constants, fresh)
    if reg.op == "+":
        assert reg.right is not None
        a = _modal(box, reg.left, body, constants, fresh)
        b = _modal(box, reg.right, body, constants, fresh)
        return ("and" if box else "or", a, b)
    fresh[0] += 1
    var = f"*{fresh[0]}"  # no variable a user can write has a '*'

    step = _modal(box, reg.left, ("var", var), constants, fresh)
    return ("nu", var, ("and", body, step)) if box else ("mu", var, ("or", body, step))


def _free(node: Node) -> set[str]:
    op = node[0]
    if op == "var":
        return {str(node[1])}
    if op in ("and", "or"):
        return _free(node[1]) | _free(node[2])  # type: ignore[arg-type]
    if op in ("dia", "box"):
        return _free(node[2])  # type: ignore[arg-type]
    if op in ("mu", "nu"):
        return _free(node[2]) - {str(node[1])}  # type: ignore[arg-type]
    return set()


def _check_alternation(node: Node, outer: dict[str, str]) -> None:
    """Refuse a fixpoint that uses the variable of an enclosing one of the other kind."""
    op = node[0]
    if op in ("mu", "nu"):
        for v in _free(node):
            if v in outer and outer[v] != op:
                shown = v if not v.startswith("*") else "that of a starred modality"
                raise MuError(f"the formula is not alternation-free: a {op} uses the "
                              f"variable of an enclosing {outer[v]} ({shown})")
        inner = dict(outer)
        inner[str(node[1])] = str(op)
        _check_alternation(node[2], inner)  # type: ignore[arg-type]
    elif op in ("and", "or"):
        _check_alternation(node[1], outer)  # type: ignore[arg-type]
        _check_alternation(node[2], outer)  # type: ignore[arg-type]
    elif op in ("dia", "box"):
        _check_alternation(node[2], outer)  # type: ignore[arg-type]


def evaluate(f: F.MuFormula, lts: LTS, constants: dict[str, Value] | None = None
             ) -> BoolArray:
    """The states of ``lts`` (taken as it is: add end loops first if wanted) where
    ``f`` holds."""
    consts = constants or {}
    node = _translate(f, True, {}, consts, [0])
    _check_alternation(node, {})
    n = lts.num_states
    src, dst = lts.src, lts.dst
    label_masks: dict[int, npt.NDArray[np.bool_]] = {}

    def transitions(match: Callable[[str], bool]) -> npt.NDArray[np.bool_]:
        key = id(match)
        found = label_masks.get(key)
        if found is None:
            per_label = np.array([match(t) for t in lts.labels], dtype=bool)
            found = per_label[lts.lab] if lts.num_transitions else np.zeros(0, dtype=bool)
            label_masks[key] = found
        return found

    def diamond(mask: npt.NDArray[np.bool_], target: BoolArray) -> BoolArray:
        out = np.zeros(n, dtype=bool)
        sel = mask & target[dst]
        out[src[sel]] = True
        return out

    free: dict[int, frozenset[str]] = {}
    closed: dict[int, BoolArray] = {}
    last: dict[int, BoolArray] = {}

    def free_of(node: Node) -> frozenset[str]:
        found = free.get(id(node))
        if found is None:
            found = free[id(node)] = frozenset(_free(node))
        return found

    def ev(node: Node, env: dict[str, BoolArray]) -> BoolArray:
        """The value of ``node``; a closed one is computed once, and a fixpoint starts
        from its previous solution: in an alternation-free formula every variable free
        in a mu is a mu's, and only grows (and the same for nu, shrinking), so that
        solution is still on the right side of the new one (Emerson and Lei)."""
        key = id(node)
        if key in closed:
            return closed[key]
        value = compute(node, env)
        if not free_of(node):
            closed[key] = value
        return value

    def compute(node: Node, env: dict[str, BoolArray]) -> BoolArray:
        op = node[0]
        if op == "T":
            return np.ones(n, dtype=bool)
        if op == "F":
            return np.zeros(n, dtype=bool)
        if op == "var":
            return env[str(node[1])]
        if op == "and":
            return ev(node[1], env) & ev(node[2], env)  # type: ignore[arg-type]
        if op == "or":
            return ev(node[1], env) | ev(node[2], env)  # type: ignore[arg-type]
        if op in ("dia", "box"):
            mask = transitions(node[1])  # type: ignore[arg-type]
            inner = ev(node[2], env)  # type: ignore[arg-type]
            if op == "dia":
                return diamond(mask, inner)
            return ~diamond(mask, ~inner)
        var, body = str(node[1]), node[2]
        current = last.get(id(node))
        if current is None:
            current = np.zeros(n, dtype=bool) if op == "mu" else np.ones(n, dtype=bool)
        inner_env = dict(env)
        while True:
            inner_env[var] = current
            nxt = ev(body, inner_env)  # type: ignore[arg-type]
            if np.array_equal(nxt, current):
                last[id(node)] = current
                return current
            current = nxt

    return ev(node, {})


def holds_at_initial(f: F.MuFormula, lts: LTS, constants: dict[str, Value] | None = None,
                     *, end_loops: bool = True) -> bool:
    """Whether ``f`` holds in the initial state of ``lts`` (with its end loops)."""
    target = with_end_loops(lts) if end_loops else lts
    return bool(evaluate(f, target, constants)[target.initial])
