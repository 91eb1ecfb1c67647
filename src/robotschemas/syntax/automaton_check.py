"""Static checks of ``automaton`` blocks (basic schemas given by a port automaton).

Examples
--------
>>> from .parser import parse_program
>>> from .model import build_model
>>> prog = parse_program("automaton R(a)(b) {\\n initial s0\\n ok s1\\n s0 -> s1 : c?v\\n}")
>>> m, _ = build_model(prog)
>>> [d.message for d in check_automaton(prog.statements[0], m)]
["'c' is not an input port of R"]
"""

from __future__ import annotations

from ..errors import Diagnostic
from ..expressions import CONSTANTS
from . import ast as A
from .model import Model

__all__ = ["check_automaton"]


def check_automaton(decl: A.AutomatonDecl, model: Model) -> list[Diagnostic]:
    diags: list[Diagnostic] = []
    name = decl.head.name

    def err(msg: str, node: object) -> None:
        diags.append(Diagnostic("error", msg, getattr(node, "span")))  # noqa: B009

    ins, outs = set(decl.head.ins or ()), set(decl.head.outs or ())
    results = set(decl.head.result_names)
    params = set(decl.head.param_names)
    constants = set(CONSTANTS) | set(model.enum_constants)
    arity: dict[str, int] = {}

    def use_state(state: str, n: int, node: object) -> None:
        if state in arity and arity[state] != n:
            err(f"state '{state}' is used with {n} argument(s) here and {arity[state]} "
                "elsewhere", node)
        arity.setdefault(state, n)

    def names_ok(e: A.Expr, env: set[str]) -> None:
        for v in A.expr_vars(e):
            if v.name not in env and v.name not in constants:
                err(f"'{v.name}' is not bound here", v)

    initials = [i for i in decl.items if isinstance(i, A.AutoInitial)]
    if len(initials) != 1:
        diags.append(Diagnostic(
            "error", f"automaton {name} must name exactly one initial state "
            f"(found {len(initials)})", decl.head.span))
    for i in initials:
        use_state(i.state.name, len(i.state.args), i.state)
        for a in i.state.args:
            names_ok(a, params)
    finals: dict[str, str] = {}
    for item in decl.items:
        if isinstance(item, A.AutoFinal):
            for s in item.states:
                if finals.get(s, item.kind) != item.kind:
                    err(f"state '{s}' cannot be both an ok and an abort end", item)
                finals[s] = item.kind
    for item in decl.items:
        if not isinstance(item, A.AutoTransition):
            continue
        use_state(item.source.name, len(item.source.params), item.source)
        use_state(item.target.name, len(item.target.args), item.target)
        if item.source.name in finals:
            diags.append(Diagnostic(
                "warning", f"'{item.source.name}' is an end state: transitions out of it are "
                "never taken", item.span))
        env = params | set(item.source.params)
        if item.guard is not None:
            names_ok(item.guard, env)
        read_ports: set[str] = set()
        written: set[str] = set()
        ticks = 0
        for act in item.actions:
            if isinstance(act, A.ReadAction):
                if act.port not in ins:
                    err(f"'{act.port}' is not an input port of {name}", act)
                if act.port in read_ports:
                    err(f"one transition reads '{act.port}' twice", act)
                read_ports.add(act.port)
                if act.var is not None:
                    env = env | {act.var}
            elif isinstance(act, A.TickAction):
                ticks += 1
        if ticks and len(item.actions) > 1:
            err("a 'tick' transition cannot read or write ports", item)
        for act in item.actions:
            if isinstance(act, A.WriteAction):
                if act.port not in outs:
                    err(f"'{act.port}' is not an output port of {name}", act)
                if act.port in written:
                    err(f"one transition writes '{act.port}' twice", act)
                written.add(act.port)
                names_ok(act.value, env)
            elif isinstance(act, A.SetAction):
                if act.name not in results:
                    err(f"'{act.name}' is not a result of {name}", act)
                names_ok(act.value, env)
        for a in item.target.args:
            names_ok(a, env)
    for s in finals:
        if s not in arity:
            diags.append(Diagnostic(
                "warning", f"end state '{s}' is never reached by a transition", decl.span))
    return diags
