"""Static checks of RS programs (``rs check``).

Reported as diagnostics with spans: undefined names; wrong number of parameters, ports
or results; ``connect`` / ``expose`` naming a component or port that does not exist or
joining ports in the wrong direction; ports used as both input and output of a
sequential composition; duplicate and reserved definitions; unguarded recursion; names
in parameters that nothing binds; primitives with the wrong arguments; malformed
automata.

Examples
--------
>>> from .parser import parse_program
>>> res = check_program(parse_program("schema A\\nX = A ; Y\\nT = X ; T", "f.rs"))
>>> [d.message for d in res.errors]
["undefined schema or definition 'Y'"]
>>> res = check_program(parse_program("schema A\\nX = X ; A", "f.rs"))
>>> [d.message for d in res.errors]
["unguarded recursion: 'X' can reach itself before any process takes a step"]
"""

from __future__ import annotations

import difflib
import gc
from dataclasses import dataclass

from ..errors import Diagnostic
from ..expressions import CONSTANTS
from . import ast as A
from .automaton_check import check_automaton
from .guards import check_guarded
from .interface import concurrent_parts, is_concurrent, term_interface
from .model import Model, SchemaInfo, build_model
from .property_check import check_properties

__all__ = ["CheckResult", "bound_names", "check_program", "nesting_depth"]


@dataclass
class CheckResult:
    model: Model
    diagnostics: list[Diagnostic]

    @property
    def errors(self) -> list[Diagnostic]:
        return [d for d in self.diagnostics if d.severity == "error"]

    @property
    def ok(self) -> bool:
        return not self.errors


def bound_names(t: A.Term, model: Model | None = None) -> set[str]:
    """Names bound by ``<...>`` anywhere inside ``t`` (what ``t : Q`` passes to Q)."""
    names: set[str] = set()
    for s in A.subterms(t):
        if isinstance(s, A.Instance | A.Primitive):
            names.update(s.results)
    return names


def check_program(program: A.Program) -> CheckResult:
    """Every static check of ``docs/language.md`` section 9, in file order.

    Never raises for a parsed program: a program nested so deeply that the checks would
    exhaust Python's stack gets one diagnostic saying so.
    """
    collecting = gc.isenabled()
    gc.disable()  # the checks build no cycles; collecting while they run doubles the cost
    try:
        return _check(program)
    except RecursionError:
        return CheckResult(Model(program), [_too_deep(program)])
    finally:
        if collecting:
            gc.enable()


def _too_deep(program: A.Program) -> Diagnostic:
    """The error for a program nested too deeply to check, at its deepest statement."""
    message = "the program is nested too deeply to check"
    if not program.statements:
        return Diagnostic("error", message)
    depth, stmt = max(((nesting_depth(s), s) for s in program.statements),
                      key=lambda pair: pair[0])
    if isinstance(stmt, A.PortDecl | A.PropertyDecl):
        return Diagnostic("error", message, stmt.span)
    return Diagnostic("error", f"{message}: '{stmt.head.name}' nests {depth:,} levels "
                      "deep (write it as several definitions)", stmt.head.span)


def nesting_depth(node: object) -> int:
    """How deeply terms and expressions nest in ``node`` (a statement, term or
    expression; ``A`` is 1, ``A ; B`` is 2), counted without recursion.

    >>> from .parser import parse_term
    >>> nesting_depth(parse_term("A")), nesting_depth(parse_term("A ; (B, C # D[1 + 2])"))
    (1, 6)
    """
    deepest = 0
    stack = [(node, 1)]
    while stack:
        n, depth = stack.pop()
        inner: list[object]
        if isinstance(n, A.Definition | A.AutomatonDecl | A.AutoTransition | A.AutoInitial
                      | A.WriteAction | A.SetAction):
            depth -= 1  # containers: only terms and expressions count as levels
        deepest = max(deepest, depth)
        if isinstance(n, A.Definition):
            inner = [n.body]
        elif isinstance(n, A.AutomatonDecl):
            inner = list(n.items)
        elif isinstance(n, A.AutoTransition):
            inner = [n.guard, *n.target.args, *n.actions]
        elif isinstance(n, A.AutoInitial):
            inner = list(n.state.args)
        elif isinstance(n, A.WriteAction | A.SetAction):
            inner = [n.value]
        elif isinstance(n, A.Compose):
            inner = [n.left, n.right]
        elif isinstance(n, A.Network | A.Assemblage):
            inner = list(n.components)
        elif isinstance(n, A.Instance):
            inner = [a.value for a in n.args]
        elif isinstance(n, A.Primitive):
            inner = list(n.args)
        elif isinstance(n, A.BinOp):
            inner = [n.left, n.right]
        elif isinstance(n, A.Unary):
            inner = [n.operand]
        elif isinstance(n, A.Call):
            inner = list(n.args)
        else:
            continue
        stack.extend((c, depth + 1) for c in inner if c is not None)
    return deepest


def _check(program: A.Program) -> CheckResult:
    model, diags = build_model(program)
    checker = _Checker(model, diags)
    for stmt in program.statements:
        if isinstance(stmt, A.Definition):
            info = model.schemas.get(stmt.head.name)
            if info is not None and info.statement is stmt:
                checker.definition(stmt, info)
        elif isinstance(stmt, A.AutomatonDecl):
            info = model.schemas.get(stmt.head.name)
            if info is not None and info.statement is stmt:
                diags.extend(check_automaton(stmt, model))
    diags.extend(check_guarded(model))
    if any(isinstance(s, A.PropertyDecl) for s in program.statements):
        diags.extend(check_properties(program, model))
    diags.sort(key=lambda d: (d.span.line, d.span.col))
    return CheckResult(model, _dedupe(diags))


def _dedupe(diags: list[Diagnostic]) -> list[Diagnostic]:
    seen: set[tuple[str, int, int, str]] = set()
    out = []
    for d in diags:
        key = (d.span.file, d.span.line, d.span.col, d.message)
        if key not in seen:
            seen.add(key)
            out.append(d)
    return out


class _Checker:
    def __init__(self, model: Model, diags: list[Diagnostic]) -> None:
        self.model = model
        self.diags = diags
        self.constants = set(CONSTANTS) | set(model.enum_constants)
        self._hints: dict[str, str] = {}  # undefined name -> its "did you mean" (once)

    def hint(self, name: str) -> str:
        """``; did you mean 'X'?`` for an undefined ``name`` (computed once per name)."""
        if name not in self._hints:
            close = difflib.get_close_matches(name, list(self.model.schemas), n=1)
            self._hints[name] = f"; did you mean '{close[0]}'?" if close else ""
        return self._hints[name]

    def error(self, message: str, node: object) -> None:
        span = getattr(node, "span", None)
        self.diags.append(Diagnostic("error", message, span) if span else
                          Diagnostic("error", message))

    def warn(self, message: str, node: object) -> None:
        span = getattr(node, "span", None)
        self.diags.append(Diagnostic("warning", message, span) if span else
                          Diagnostic("warning", message))

    # ------------------------------------------------------------ definitions
    def definition(self, d: A.Definition, info: SchemaInfo) -> None:
        params = set(info.params)
        if d.restriction and not isinstance(d.body, A.Instance | A.Primitive):
            self.error("a restriction (==) defines a new schema from one instance, e.g. "
                       "'AX[v1, v2] == A[3, v1, v2]'", d.body)
        iface = term_interface(d.body, self.model, report=self.diags.append)
        if d.head.ins is not None:
            self._head_ports(d, iface.ins, iface.outs)
        bound = bound_names(d.body, self.model)
        for r in d.head.results or ():
            if r.name not in bound:
                self.error(f"result '{r.name}' of '{d.head.name}' is never bound in its body",
                           d.head)
        self.term(d.body, params, params)

    def _head_ports(self, d: A.Definition, ins: tuple[str, ...], outs: tuple[str, ...]) -> None:
        hi, ho = set(d.head.ins or ()), set(d.head.outs or ())
        for p in sorted(hi - set(ins)):
            self.error(f"'{d.head.name}' declares input port '{p}' but its body has none "
                       "such", d.head)
        for p in sorted(ho - set(outs)):
            self.error(f"'{d.head.name}' declares output port '{p}' but its body has none "
                       "such", d.head)
        for p in sorted(set(ins) - hi):
            self.error(f"the body of '{d.head.name}' has input port '{p}', which its head "
                       "does not declare", d.head)
        for p in sorted(set(outs) - ho):
            self.error(f"the body of '{d.head.name}' has output port '{p}', which its head "
                       "does not declare", d.head)

    # ------------------------------------------------------------------ terms
    def term(self, t: A.Term, env: set[str], params: set[str]) -> None:
        if isinstance(t, A.Instance):
            self.instance(t, env)
        elif isinstance(t, A.Primitive):
            self.primitive(t, env, params)
        elif isinstance(t, A.Compose):
            self.term(t.left, env, params)
            if t.op in (":", "::", ":;"):
                self.term(t.right, env | bound_names(t.left, self.model), params)
            else:
                self.term(t.right, env, params)
        elif is_concurrent(t):
            comps, _, _, _ = concurrent_parts(t)
            for c in comps:
                self.term(c, env, params)

    def exprs(self, exprs: list[A.Expr], env: set[str]) -> None:
        for e in exprs:
            for v in A.expr_vars(e):
                if v.name not in env and v.name not in self.constants:
                    self.error(f"'{v.name}' is not bound here (not a parameter, nor bound by "
                               "'<...>' before ':')", v)

    def instance(self, t: A.Instance, env: set[str]) -> None:
        info = self.model.schemas.get(t.name)
        if info is None:
            self.error(f"undefined schema or definition '{t.name}'{self.hint(t.name)}", t)
            self.exprs([a.value for a in t.args], env)
            return
        params = info.params
        given: dict[str, A.Arg] = {}
        positional = [a for a in t.args if a.name is None]
        if len(positional) > len(params):
            self.error(f"'{t.name}' takes {_count(len(params), 'parameter')}, given "
                       f"{len(t.args)}", t)
        for name, a in zip(params, positional, strict=False):
            given[name] = a
        for a in t.args:
            if a.name is None:
                continue
            if a.name not in params:
                self.error(f"'{t.name}' has no parameter '{a.name}'", a)
            elif a.name in given:
                self.error(f"parameter '{a.name}' of '{t.name}' is given twice", a)
            else:
                given[a.name] = a
        missing = [p for p in params if p not in given]
        if missing and len(positional) <= len(params):
            self.error(f"'{t.name}' takes {_count(len(params), 'parameter')} "
                       f"({', '.join(params)}); missing {', '.join(missing)}", t)
        if t.ins is not None and len(t.ins) != len(info.ins):
            self.error(f"'{t.name}' has {_count(len(info.ins), 'input port')}, "
                       f"{len(t.ins)} given", t)
        if t.outs is not None and len(t.outs) != len(info.outs):
            self.error(f"'{t.name}' has {_count(len(info.outs), 'output port')}, "
                       f"{len(t.outs)} given", t)
        if t.results and len(t.results) != len(info.results):
            self.error(f"'{t.name}' has {_count(len(info.results), 'result')}, "
                       f"{len(t.results)} bound", t)
        if len(set(t.results)) != len(t.results):
            self.error("a result name is bound twice in one instance", t)
        self.exprs([a.value for a in t.args], env)

    def primitive(self, t: A.Primitive, env: set[str], params: set[str]) -> None:
        nargs, nres = A.PRIMITIVES[t.name]
        want = nargs or 0
        if len(t.args) != want:
            takes = "no arguments" if nargs is None else _count(want, "argument")
            self.error(f"{t.name} takes {takes}, given {len(t.args)}", t)
            return
        if len(t.results) > nres:
            self.error(f"{t.name} binds {_count(nres, 'result')}, given {len(t.results)}", t)
        if t.name in ("IN", "OUT"):
            port = t.args[0]
            if not isinstance(port, A.Var):
                self.error(f"the first argument of {t.name} must be a port name", port)
            elif port.name in params:
                self.warn(f"'{port.name}' names a port here, not the parameter "
                          f"'{port.name}' (port names are static)", port)
            if t.name == "OUT":
                self.exprs([t.args[1]], env)
        elif t.name in ("EXISTS", "LOCATE"):
            s = t.args[0]
            if not isinstance(s, A.Var):
                self.error(f"the argument of {t.name} must be a schema name", s)
            elif s.name not in self.model.schemas and s.name not in env:
                self.error(f"{t.name}[{s.name}]: '{s.name}' is neither a schema nor a bound "
                           "name", s)
        elif t.name == "DELAY":
            self.exprs([t.args[0]], env)


def _count(n: int, what: str) -> str:
    return f"{n} {what}" + ("" if n == 1 else "s")

