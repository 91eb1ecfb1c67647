"""The nodes that evaluate on the blackboard, as blackboard sites (``docs/bt.md``).

``Script``, ``ScriptCondition``, ``SetBlackboard``, ``UnsetBlackboard``,
``Precondition`` and ``Switch2``..``Switch6``, and the pre-conditions (``_failureIf``,
``_successIf``, ``_skipIf``, ``_while``) and post-conditions (``_onSuccess``,
``_onFailure``, ``_post``) any node may carry.  Each evaluation is a *site* of the
tree's :class:`robotschemas.bt.blackboard.Board`: a definition whose body, given when
the whole tree is mapped, asks the blackboard automaton for the outcome (or picks any
outcome where an entry is not tracked) and continues with that outcome's branch.
"""

from __future__ import annotations

from .blackboard import UNSET, condition
from .blocks import (
    Handler,
    NodeMapper,
    Scope,
    attr_value,
    children,
    define,
    err,
    one_child,
    parse_attr,
    site_def,
    status_branch,
)
from .model import Element
from .names import parse_number
from .script import Script, ScriptError, run_script

__all__ = ["HANDLERS", "POST", "PRE", "post_conditions", "pre_conditions", "precondition",
           "script_node", "set_blackboard", "switch"]

PRE = ("_failureIf", "_successIf", "_skipIf", "_while")
POST = ("_onSuccess", "_onFailure", "_post", "_onHalted")


def pre_conditions(m: NodeMapper, el: Element, sc: Scope, name: str) -> str:
    """``_failureIf``, ``_successIf``, ``_skipIf``, ``_while``, checked in that
    order when the node starts; ``_while`` also at every tick while it runs."""
    checks = [(a, parse_attr(el, a)) for a in PRE if el.has(a)]
    reads = tuple(dict.fromkeys(sc.entry(k) for _, s in checks for k in s.reads))
    local = {sc.entry(k): k for _, s in checks for k in s.reads}

    def evaluate(env: dict[str, object]) -> tuple[str, dict[str, object]]:
        inner = {local[k]: v for k, v in env.items() if k in local and v != UNSET}
        for attr, script in checks:
            try:
                value = run_script(script, inner)[1]
            except ScriptError:
                return "error", env
            outcome = condition(value)
            if outcome == "error":
                return "error", env
            holds = outcome == "true"
            if attr == "_while" and not holds:
                return "skip", env
            if attr != "_while" and holds:
                return {"_failureIf": "fail", "_successIf": "succeed",
                        "_skipIf": "skip"}[attr], env
        return "run", env

    body = name
    if el.has("_while"):
        watch = m.prog.fresh(f"{sc.prefix}_L{el.span.line}_While")
        site = m.board.script_site(parse_attr(el, "_while"),
                                   ("true", "false", "error"), el.where, sc.entry,
                                   condition)
        check = site_def(m, el, sc, site, {"true": "NULL"}, "WhileCheck")
        m.prog.define_as(watch, f"DELAY[1] ; ({check} : {watch})",
                         f"{el.where} _while at every tick")
        body = m.prog.define(f"{sc.prefix}_L{el.span.line}_Guarded",
                             f"{name} # ({watch} ; {sc.neutral})",
                             f"{el.where} halted when _while fails")
    site = m.board.add(("fail", "succeed", "skip", "run", "error"), reads, (),
                       evaluate, el.where)
    return site_def(m, el, sc, site, {"fail": "ABORT", "succeed": "NULL",
                                      "skip": sc.neutral, "run": body}, "Pre")


def post_conditions(m: NodeMapper, el: Element, sc: Scope, name: str) -> str:
    """``_onSuccess`` / ``_onFailure``, then ``_post``, when the node ends."""
    if el.has("_onHalted"):
        m.prog.warnings.append(f"{el.where}: _onHalted is ignored: a killed RS "
                               "process runs nothing")

    def run(attrs: tuple[str, ...], end: str) -> str:
        steps = []
        for a in attrs:
            if el.has(a):
                site = m.board.script_site(parse_attr(el, a), ("ok", "error"),
                                           el.where, sc.entry)
                steps.append(site_def(m, el, sc, site, {"ok": "NULL", "error": "NULL"},
                                      a.strip("_").capitalize()))
        return " ; ".join([*steps, end])

    ok = run(("_onSuccess", "_post"), "NULL")
    ko = run(("_onFailure", "_post"), "ABORT")
    if ok == "NULL" and ko == "ABORT":
        return name
    return m.prog.define(f"{sc.prefix}_L{el.span.line}_Post",
                         status_branch(m.prog, name, f"({ok})", f"({ko})"),
                         f"{el.where} post-conditions")


def script_node(m: NodeMapper, el: Element, sc: Scope) -> str:
    """``Script`` / ``ScriptCondition``: the ``code`` run on the blackboard."""
    script = parse_attr(el, "code")
    if el.tag == "Script":
        site = m.board.script_site(script, ("ok", "error"), el.where, sc.entry)
        return site_def(m, el, sc, site, {"ok": "NULL"}, "Script")
    site = m.board.script_site(script, ("true", "false", "error"), el.where,
                               sc.entry, condition)
    return site_def(m, el, sc, site, {"true": "NULL"}, "ScriptCondition")


def set_blackboard(m: NodeMapper, el: Element, sc: Scope) -> str:
    """``SetBlackboard`` / ``UnsetBlackboard``: one entry written."""
    if el.tag == "UnsetBlackboard":
        key = el.attr("key")
        if key is None:
            raise err(el, "<UnsetBlackboard> needs the attribute key")
        stmt: tuple[object, ...] = ("set", ":=", key.strip("{}"), ("lit", UNSET))
    else:
        out, value = el.attr("output_key"), el.attr("value")
        if out is None or value is None:
            raise err(el, "<SetBlackboard> needs the attributes value and output_key")
        v = value.strip()
        src = ("var", v[1:-1]) if v.startswith("{") and v.endswith("}") else \
            ("lit", attr_value(value))
        stmt = ("set", ":=", out.strip("{}"), src)
    reads = (str(stmt[3][1]),) if stmt[3][0] == "var" else ()  # type: ignore[index]
    script = Script(el.tag, (stmt,), reads, (str(stmt[2]),))
    site = m.board.script_site(script, ("ok", "error"), el.where, sc.entry)
    return site_def(m, el, sc, site, {"ok": "NULL"}, el.tag)


def precondition(m: NodeMapper, el: Element, sc: Scope) -> str:
    """``Precondition``: the child if ``if`` holds when it starts, else ``else``."""
    child = one_child(m, el, sc)
    script = parse_attr(el, "if")
    otherwise = (el.attr("else", "FAILURE") or "FAILURE").strip().upper()
    if otherwise not in ("SUCCESS", "FAILURE", "SKIPPED", "RUNNING"):
        raise err(el, f"<Precondition> else=\"{otherwise}\": expected SUCCESS, "
                  "FAILURE, SKIPPED or RUNNING")
    site = m.board.script_site(script, ("true", "false", "error"), el.where,
                               sc.entry, condition)
    if otherwise == "RUNNING":  # wait: the condition again at every tick
        k = m.prog.port()
        check = site_def(m, el, sc, site, {"true": "NULL"}, "If")
        loop = m.prog.fresh(f"{sc.prefix}_L{el.span.line}_Wait")
        m.prog.define_as(loop, f"({check} : OUT[{k}, 1] : {m.prog.hang()}) ; "
                         f"DELAY[1] ; {loop}", f"{el.where} until the condition holds")
        return define(m, el, sc, f"(IN[{k}]<{k}_v> # {loop}) : {child}")
    status = {"SUCCESS": "NULL", "FAILURE": "ABORT", "SKIPPED": sc.neutral}[otherwise]
    return site_def(m, el, sc, site, {"true": child, "false": status}, "If")


def switch(m: NodeMapper, el: Element, sc: Scope) -> str:
    """``Switch2``..``Switch6``: the child of the case ``variable`` matches."""
    n = int(el.tag.removeprefix("Switch"))
    if len(el.children) != n + 1:
        raise err(el, f"<{el.tag}> must have {n + 1} children ({n} cases and the "
                  f"default), it has {len(el.children)}")
    kids = children(m, el, sc, sc.neutral)
    variable = el.attr("variable")
    if variable is None:
        raise err(el, f"<{el.tag}> needs the attribute variable")
    cases = [el.attr(f"case_{i}") for i in range(1, n + 1)]
    if "{" not in variable:
        for i, c in enumerate(cases):
            if c is not None and c == variable:
                return define(m, el, sc, kids[i])
        return define(m, el, sc, kids[n])
    key = sc.entry(variable.strip()[1:-1])

    def evaluate(env: dict[str, object]) -> tuple[str, dict[str, object]]:
        value = env.get(key, UNSET)
        for i, c in enumerate(cases):
            if c is not None and value != UNSET and (
                    str(value) == c or (parse_number(c) is not None
                                        and not isinstance(value, bool | str)
                                        and value == parse_number(c))):
                return f"case{i}", env
        return f"case{n}", env

    site = m.board.add(tuple(f"case{i}" for i in range(n + 1)), (key,), (),
                       evaluate, el.where)
    return define(m, el, sc, site_def(m, el, sc, site, {f"case{i}": k for i, k in
                                                        enumerate(kids)}, "Case"))


#: the node IDs this module maps
HANDLERS: dict[str, Handler] = {
    "Script": script_node, "ScriptCondition": script_node,
    "SetBlackboard": set_blackboard, "UnsetBlackboard": set_blackboard,
    "Precondition": precondition, **{f"Switch{k}": switch for k in range(2, 7)},
}
