"""Build the explicit port automaton of a term from the paper's constructions.

This is the second, independent construction of a term's meaning: where the on-the-fly
semantics (``semantics/``) interprets terms directly, this module composes explicit
automata with :mod:`.compose` (network, hiding, ``;||``, ``:||``, ``#||``) from the
automata of primitives and basic schemas (:mod:`.build`).  It covers the atomic
operators; ``::``, ``:;``, defined schemas (recursion), EXISTS and Definition 7 sharing
are outside it (:class:`Unsupported`).

Examples
--------
>>> from ..syntax.parser import parse_program, parse_term
>>> from ..syntax.check import check_program
>>> model = check_program(parse_program("port p, q")).model
>>> pa = term_automaton(parse_term("IN[p]<v> : OUT[q, v]"), model)
>>> pa.inputs, pa.outputs, len(pa.ok)
(('p',), ('q',), 2)
"""

from __future__ import annotations

from collections.abc import Mapping

from ..errors import RSError, RSRuntimeError
from ..expressions import Value, evaluate
from ..syntax import ast as A
from ..syntax.interface import concurrent_parts, is_concurrent, term_interface, wire
from ..syntax.model import Model
from .build import abstract, from_automaton, primitive
from .compose import bitranscondition, hide, network, precondition, sequential, transcondition
from .pa import Binds, PortAutomaton

__all__ = ["Unsupported", "term_automaton"]


class Unsupported(RSError):
    """The term uses a construct the explicit constructions do not cover."""


def term_automaton(t: A.Term, model: Model, env: Mapping[str, Value] | None = None,
                   timed: bool = True) -> PortAutomaton:
    """The port automaton of ``t`` built from the paper's constructions."""
    base: dict[str, Value] = dict(model.enum_constants)
    base.update(env or {})
    return _build(t, model, base, timed)


def _domains(model: Model, ports: tuple[str, ...]) -> dict[str, tuple[Value, ...]]:
    return {p: tuple(model.domain(p)) for p in ports}


def _build(t: A.Term, model: Model, env: dict[str, Value], timed: bool) -> PortAutomaton:
    if isinstance(t, A.Primitive):
        return _primitive(t, model, env, timed)
    if isinstance(t, A.Instance):
        return _instance(t, model, env, timed)
    if isinstance(t, A.Compose):
        if t.op == ";":
            return sequential(_build(t.left, model, env, timed),
                              _build(t.right, model, env, timed))
        if t.op == ":":
            right = t.right

            def make_q(binds: Binds) -> PortAutomaton:
                local = dict(env)
                local.update(binds)
                return _build(right, model, local, timed)

            q_iface = term_interface(right, model)
            return precondition(_build(t.left, model, env, timed), make_q,
                                ports=(q_iface.ins, q_iface.outs))
        if t.op == "##":
            return transcondition(_build(t.left, model, env, timed),
                                  _build(t.right, model, env, timed))
        if t.op == "#":
            return bitranscondition(_build(t.left, model, env, timed),
                                    _build(t.right, model, env, timed))
        raise Unsupported(f"'{t.op}' is defined by recursion; the explicit constructions "
                          "cover the atomic operators only")
    if is_concurrent(t):
        comps, conn, expose, is_asm = concurrent_parts(t)
        pas = [_build(c, model, env, timed) for c in comps]
        ifaces = [term_interface(c, model) for c in comps]
        w = wire(ifaces, comps, conn, expose, is_asm)
        net = network(pas, w)
        if not is_asm:
            return net
        keep = {p: n for n, p in (w.exposed or {}).items()}
        return hide(net, keep)
    raise Unsupported(f"no explicit construction for {type(t).__name__}")


def _primitive(t: A.Primitive, model: Model, env: dict[str, Value], timed: bool
               ) -> PortAutomaton:
    name = t.name
    if name in ("NULL", "STOP", "ABORT", "INF", "RAN"):
        return primitive(name)
    if name in ("IN", "OUT"):
        port = t.args[0]
        assert isinstance(port, A.Var)
        doms = _domains(model, (port.name,))
        if name == "IN":
            return primitive("IN", port=port.name, result=t.results[0] if t.results else None,
                             domains=doms)
        try:
            value = evaluate(t.args[1], env)
        except RSRuntimeError:
            return primitive("ABORT")
        return primitive("OUT", port=port.name, value=value, domains=doms)
    if name == "DELAY":
        try:
            d = evaluate(t.args[0], env)
        except RSRuntimeError:
            return primitive("ABORT")
        if isinstance(d, bool) or not isinstance(d, int | float):
            return primitive("ABORT")
        return primitive("DELAY", delay=d, timed=timed)
    raise Unsupported(f"{name} has no explicit construction here (it depends on which SIs "
                      "are alive)")


def _instance(t: A.Instance, model: Model, env: dict[str, Value], timed: bool
              ) -> PortAutomaton:
    info = model.schemas.get(t.name)
    if info is None:
        raise Unsupported(f"undefined schema '{t.name}'")
    ins = t.ins if t.ins is not None else info.ins
    outs = t.outs if t.outs is not None else info.outs
    pm = dict((*zip(info.ins, ins, strict=False), *zip(info.outs, outs, strict=False)))
    given: dict[str, A.Expr] = {}
    positional = [a.value for a in t.args if a.name is None]
    for p, v in zip(info.params, positional, strict=False):
        given[p] = v
    for a in t.args:
        if a.name is not None:
            given[a.name] = a.value
    try:
        args = {p: evaluate(given[p], env) for p in info.params}
    except RSRuntimeError:
        return primitive("ABORT")
    results = tuple(t.results)
    names = tuple(pm.get(p, p) for p in (*info.ins, *info.outs))
    if info.kind == "automaton":
        assert isinstance(info.statement, A.AutomatonDecl)
        return from_automaton(info.statement, args, pm, results, _domains(model, names),
                              timed=timed)
    if info.kind == "basic":
        res = [(r, tuple(model.result_domain(spec)))
               for r, spec in zip(results, info.results, strict=False)]
        return abstract(tuple(pm.get(p, p) for p in info.ins),
                        tuple(pm.get(p, p) for p in info.outs), _domains(model, names), res)
    raise Unsupported(f"'{t.name}' is a defined schema; the explicit constructions cover "
                      "basic schemas and the atomic operators")
