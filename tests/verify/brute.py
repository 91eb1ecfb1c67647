"""A brute-force LTL evaluator, written apart from the checker, for cross-checks.

It evaluates the parsed formula (patterns expanded by their documented expansions,
everything else as docs/properties.md defines it) directly on one ultimately periodic
run, and finds runs of a small explicit LTS by enumerating lassos.  It shares nothing
with the checker's translation: no negation normal form, no automaton, no product;
time bounds are evaluated by walking the run and counting ticks; value variables by
looking at the label where they are bound.

A run is a list of positions ``(state, label)`` and the index where its cycle starts;
``label`` is None for the step that keeps an ended (dead) state for ever.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from dataclasses import dataclass

from robotschemas.expressions import Value, format_value
from robotschemas.semantics.lts import ABORT, LTS, OK, RUNNING
from robotschemas.verify import formula as F
from robotschemas.verify.patterns import expand
from robotschemas.verify.variables import label_value


@dataclass(frozen=True)
class Run:
    states: tuple[int, ...]
    labels: tuple[str | None, ...]
    loop: int

    def succ(self, i: int) -> int:
        return i + 1 if i + 1 < len(self.states) else self.loop


def runs(lts: LTS, max_len: int, start: int | None = None) -> Iterator[Run]:
    """Every lasso of at most ``max_len`` positions from ``start`` (default: the
    initial state)."""
    succ = lts.successors()

    def go(path: list[int], labels: list[str]) -> Iterator[Run]:
        s = path[-1]
        if not succ[s]:  # dead: it stays there for ever
            yield Run(tuple(path), (*labels, None), len(path) - 1)
            return
        for a, t in succ[s]:
            text = lts.labels[a]
            for j, p in enumerate(path):
                if p == t:
                    yield Run(tuple(path), (*labels, text), j)
            if len(path) < max_len:
                yield from go([*path, t], [*labels, text])

    yield from go([lts.initial if start is None else start], [])


def stuck(lts: LTS, s: int) -> bool:
    if int(lts.status[s]) != RUNNING:
        return False
    return all(lts.labels[a] == "tick" and t == s for a, t in lts.successors()[s])


class Evaluator:
    """Evaluates formulas on runs of one LTS (``constants`` and ``domain`` as in the
    program the LTS comes from)."""

    def __init__(self, lts: LTS, constants: Mapping[str, Value],
                 domain: Mapping[str, tuple[Value, ...]]) -> None:
        self.lts = lts
        self.constants = constants
        self.domain = domain
        self._stuck = {s: stuck(lts, s) for s in range(lts.num_states)}

    def holds(self, f: F.Formula, run: Run) -> bool:
        return self._eval(expand(f), run, {})[0]

    # a formula's value at every position of the run
    def _eval(self, f: F.Formula, run: Run, env: dict[str, Value | None]) -> list[bool]:
        n = len(run.states)
        here = self._binds_here(f, self._free_vars(f) - set(env))
        if here:
            return self._bind(f, run, env, sorted(here)[0])
        if isinstance(f, F.Atom):
            return [self._atom(f, run, i, env) for i in range(n)]
        if isinstance(f, F.Unary):
            a = self._eval(f.arg, run, env)
            if f.op == "not":
                return [not x for x in a]
            if f.op == "next":
                return [a[run.succ(i)] for i in range(n)]
            if f.bound is not None:
                return [self._walk(f.op, None, a, f.bound, run, i) for i in range(n)]
            if f.op == "eventually":
                return self._lfp(run, lambda i, v: a[i] or v[run.succ(i)])
            if f.op == "always":
                return self._gfp(run, lambda i, v: a[i] and v[run.succ(i)])
            assert f.op == "never"
            return self._gfp(run, lambda i, v: not a[i] and v[run.succ(i)])
        assert isinstance(f, F.Binary)
        a = self._eval(f.left, run, env)
        b = self._eval(f.right, run, env)
        op = f.op
        if op == "and":
            return [x and y for x, y in zip(a, b, strict=True)]
        if op == "or":
            return [x or y for x, y in zip(a, b, strict=True)]
        if op == "->":
            return [not x or y for x, y in zip(a, b, strict=True)]
        if op == "<->":
            return [x == y for x, y in zip(a, b, strict=True)]
        if op == "until" and f.bound is not None:
            return [self._walk("until", a, b, f.bound, run, i) for i in range(n)]
        if op == "until":
            return self._lfp(run, lambda i, v: b[i] or (a[i] and v[run.succ(i)]))
        if op == "unless":
            return self._gfp(run, lambda i, v: b[i] or (a[i] and v[run.succ(i)]))
        assert op == "release"
        return self._gfp(run, lambda i, v: b[i] and (a[i] or v[run.succ(i)]))

    @staticmethod
    def _lfp(run: Run, step: object) -> list[bool]:
        assert callable(step)
        v = [False] * len(run.states)
        while True:
            nxt = [bool(step(i, v)) for i in range(len(v))]
            if nxt == v:
                return v
            v = nxt

    @staticmethod
    def _gfp(run: Run, step: object) -> list[bool]:
        assert callable(step)
        v = [True] * len(run.states)
        while True:
            nxt = [bool(step(i, v)) for i in range(len(v))]
            if nxt == v:
                return v
            v = nxt

    def _walk(self, op: str, a: list[bool] | None, b: list[bool], bound: int, run: Run,
              i: int) -> bool:
        """The bounded operators, by walking from ``i`` and counting ticks."""
        ticks = 0
        k = i
        seen: set[tuple[int, int]] = set()
        while True:
            if (k, ticks) in seen:  # round the cycle without a tick: time stops
                return True
            seen.add((k, ticks))
            label = run.labels[k]
            if op == "always":
                if not b[k]:
                    return False
                if label is None:
                    return True
            else:
                if b[k]:
                    return True
                if label is None or (op == "until" and a is not None and not a[k]):
                    return False
            if label == "tick":
                ticks += 1
                if ticks > bound:
                    return op == "always"
            k = run.succ(k)

    def _atom(self, f: F.Atom, run: Run, i: int, env: Mapping[str, Value | None]) -> bool:
        s = run.states[i]
        label = run.labels[i]
        status = int(self.lts.status[s])
        if f.kind == "state":
            return {"@ok": status == OK, "@abort": status == ABORT,
                    "@end": status in (OK, ABORT), "@stuck": self._stuck[s]}[f.text]
        if f.kind == "word":
            if f.text in ("true", "false"):
                return f.text == "true"
            if label is None:
                return False
            return f.text == "any" or label == f.text
        if label is None:
            return False
        port, sep, text = F.split_label(f.text)
        if text == "_":
            return label.startswith(port + sep)
        if text in env:
            value = env[text]
            if value is None:
                return False
        else:
            value = label_value(text, self.constants)
        return label == f"{port}{sep}{format_value(value)}" if value is not None else False

    # ------------------------------------------------------------ variables
    def _free_vars(self, f: F.Formula) -> set[str]:
        if isinstance(f, F.Atom):
            if f.kind != "label":
                return set()
            text = F.split_label(f.text)[2]
            return {text} if text != "_" and label_value(text, self.constants) is None \
                else set()
        if isinstance(f, F.Unary):
            return self._free_vars(f.arg)
        assert isinstance(f, F.Binary)
        return self._free_vars(f.left) | self._free_vars(f.right)

    def _binds_here(self, f: F.Formula, variables: set[str]) -> set[str]:
        """Those of ``variables`` whose every use is in ``f`` but not all in one child
        (``f`` is the smallest subformula holding them)."""
        if isinstance(f, F.Binary):
            return self._free_vars(f.left) & self._free_vars(f.right) & variables
        if isinstance(f, F.Atom):
            return variables
        return set()

    def _bind(self, f: F.Formula, run: Run, env: dict[str, Value | None], var: str
              ) -> list[bool]:
        port, sep = self._trigger(f, var)
        out = []
        for i in range(len(run.states)):
            label = run.labels[i]
            value: Value | None = None
            if label is not None and label.startswith(port + sep):
                text = label[len(port) + len(sep):]
                for v in self.domain.get(port.rpartition(".")[2], (0, 1)):
                    if format_value(v) == text:
                        value = v
            inner = dict(env)
            inner[var] = value
            out.append(self._eval(f, run, inner)[i])
        return out

    def _trigger(self, f: F.Formula, var: str) -> tuple[str, str]:
        if isinstance(f, F.Atom):
            port, sep, text = F.split_label(f.text)
            return (port, sep) if f.kind == "label" and text == var else ("", "")
        if isinstance(f, F.Unary):
            return self._trigger(f.arg, var)
        assert isinstance(f, F.Binary)
        found = self._trigger(f.left, var)
        return found if found[0] else self._trigger(f.right, var)
