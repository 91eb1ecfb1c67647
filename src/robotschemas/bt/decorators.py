"""Decorators, ``SubTree`` and the actions without a blackboard as RS terms (``docs/bt.md``).

``Inverter`` is a status branch; ``ForceSuccess`` / ``ForceFailure`` forget the
status with ``;``; ``Repeat`` chains copies with ``:`` (``-1``: a recursive
definition); ``RetryUntilSuccessful`` is a status branch over the attempts;
``KeepRunningUntilFailure`` runs the child again one tick after each success;
``RunOnce`` remembers in a hidden blackboard entry how the child ended; ``Timeout``
races the child against a timer; ``Delay`` and ``Sleep`` are ``DELAY``;
``AlwaysSuccess`` / ``AlwaysFailure`` are ``NULL`` / ``ABORT``.  A ``SubTree`` is
expanded in place, in a :class:`Scope` that renames its blackboard entries.
"""

from __future__ import annotations

from .blocks import (
    Handler,
    NodeMapper,
    Scope,
    attr_value,
    define,
    err,
    first_success,
    int_attr,
    memory_write,
    one_child,
    site_def,
    status_branch,
    units,
)
from .model import Element
from .names import rs_name

__all__ = ["HANDLERS", "always", "delay", "force", "inverter", "keep_running", "repeat",
           "retry", "run_once", "sleep", "subtree", "timeout"]


def inverter(m: NodeMapper, el: Element, sc: Scope) -> str:
    """``Inverter``: the child's status swapped."""
    child = one_child(m, el, sc)
    return define(m, el, sc, status_branch(m.prog, child, "ABORT", "NULL"))


def force(m: NodeMapper, el: Element, sc: Scope) -> str:
    """``ForceSuccess`` / ``ForceFailure``: the child, then that status."""
    child = one_child(m, el, sc)
    end = "NULL" if el.tag == "ForceSuccess" else "ABORT"
    return define(m, el, sc, f"{child} ; {end}")


def repeat(m: NodeMapper, el: Element, sc: Scope) -> str:
    """``Repeat``: the child ``num_cycles`` times in a row (``-1``: for ever)."""
    n = int_attr(el, "num_cycles")
    child = one_child(m, el, sc)
    if n == -1:
        name = m.prog.fresh(f"{sc.prefix}_L{el.span.line}_Repeat")
        m.prog.define_as(name, f"{child} : {name}", f"{el.where} <Repeat>")
        return name
    if n < -1:
        raise err(el, f"<Repeat> num_cycles=\"{n}\": expected -1 (forever) or a "
                  "count >= 0")
    return define(m, el, sc, " : ".join([child] * n) or "NULL")


def retry(m: NodeMapper, el: Element, sc: Scope) -> str:
    """``RetryUntilSuccessful``: up to ``num_attempts`` attempts (``-1``: unbounded)."""
    n = int_attr(el, "num_attempts")
    child = one_child(m, el, sc)
    if n == -1:
        k = m.prog.port()
        loop = m.prog.fresh(f"{sc.prefix}_L{el.span.line}_Attempt")
        m.prog.define_as(loop, f"({child} : OUT[{k}, 1] : {m.prog.hang()}) ; "
                         f"{loop}", f"{el.where} one more attempt")
        return define(m, el, sc, f"IN[{k}]<{k}_v> # {loop}")
    if n < -1:
        raise err(el, f"<{el.tag}> num_attempts=\"{n}\": expected -1 (forever) or a "
                  "count >= 0")
    return define(m, el, sc, first_success(m.prog, [child] * n) if n else "ABORT")


def keep_running(m: NodeMapper, el: Element, sc: Scope) -> str:
    """``KeepRunningUntilFailure``: the child again one tick after each success."""
    child = one_child(m, el, sc)
    name = m.prog.fresh(f"{sc.prefix}_L{el.span.line}_KeepRunning")
    m.prog.define_as(name, f"{child} : (DELAY[1] ; {name})",
                     f"{el.where} <KeepRunningUntilFailure>")
    return name


def run_once(m: NodeMapper, el: Element, sc: Scope) -> str:
    """``RunOnce``: the child the first time; later skipped or its stored status."""
    child = one_child(m, el, sc)
    skip = (el.attr("then_skip", "true") or "true").strip().lower() != "false"
    key = f"(run once {sc.prefix}_L{el.span.line})"
    m.board.initial[key] = "never"
    ok = memory_write(m, el, sc, key, "ok", "RanOk")
    ko = memory_write(m, el, sc, key, "failed", "RanFailed")
    first = m.prog.define(f"{sc.prefix}_L{el.span.line}_First",
                          status_branch(m.prog, child, ok, f"{ko} : ABORT"),
                          f"{el.where} the one run")

    def evaluate(env: dict[str, object]) -> tuple[str, dict[str, object]]:
        return str(env.get(key, "never")), env

    site = m.board.add(("never", "ok", "failed"), (key,), (), evaluate, el.where)
    later = {"ok": sc.neutral if skip else "NULL",
             "failed": sc.neutral if skip else "ABORT"}
    return define(m, el, sc, site_def(m, el, sc, site, {"never": first, **later},
                                      "Once"))


def timeout(m: NodeMapper, el: Element, sc: Scope) -> str:
    """``Timeout``: the child, halted with failure at tick ``msec``."""
    d = units(m, el, "msec")
    child = one_child(m, el, sc)
    return define(m, el, sc, f"{child} # (DELAY[{d}] : ABORT)" if d else child)


def delay(m: NodeMapper, el: Element, sc: Scope) -> str:
    """``Delay``: ``delay_msec`` of waiting, then the child."""
    d = units(m, el, "delay_msec")
    child = one_child(m, el, sc)
    return define(m, el, sc, f"DELAY[{d}] ; {child}" if d else child)


def sleep(m: NodeMapper, el: Element, sc: Scope) -> str:
    """``Sleep``: ``msec`` of waiting, then success."""
    d = units(m, el, "msec")
    return define(m, el, sc, f"DELAY[{d}]" if d else "NULL")


def always(m: NodeMapper, el: Element, sc: Scope) -> str:
    """``AlwaysSuccess`` / ``AlwaysFailure``."""
    if el.children:
        raise err(el, f"<{el.tag}> takes no children")
    return define(m, el, sc, "NULL" if el.tag == "AlwaysSuccess" else "ABORT")


def subtree(m: NodeMapper, el: Element, sc: Scope) -> str:
    """``SubTree``: the tree ``ID`` expanded here, its entries remapped."""
    tid = el.attr("ID")
    if tid is None:
        raise err(el, f"<{el.tag}> needs the attribute ID")
    root = m.doc.trees.get(tid)
    if root is None:
        known = ", ".join(m.doc.trees) or "none"
        raise err(el, f"<SubTree ID=\"{tid}\">: no <BehaviorTree> has that ID "
                  f"(trees: {known})")
    if tid in sc.stack:
        raise err(el, f"<SubTree ID=\"{tid}\"> includes itself "
                  f"({' -> '.join([*sc.stack, tid])})")
    keys: dict[str, str] = {}
    auto = (el.attr("_autoremap", "false") or "").strip().lower() == "true"
    prefix = m.prog.fresh(f"{sc.prefix}_{rs_name(tid)}")
    for k, v in el.attrs:
        if k in ("ID", "name", "_autoremap") or k.startswith("_"):
            continue
        v = v.strip()
        if v == "{=}":
            keys[k] = sc.entry(k)
        elif v.startswith("{") and v.endswith("}"):
            keys[k] = sc.entry(v[1:-1])
        else:  # a literal: the subtree's own entry, set to that value
            keys[k] = f"{prefix}.{k}"
            m.board.initial[keys[k]] = attr_value(v)
    inner = Scope(prefix, (*sc.stack, tid), sc.neutral, keys, sc, auto, prefix)
    body = m.node(root, inner)
    return define(m, el, sc, body, f"SubTree_{tid}")


#: the node IDs this module maps
HANDLERS: dict[str, Handler] = {
    "Inverter": inverter, "ForceSuccess": force, "ForceFailure": force, "Repeat": repeat,
    "RetryUntilSuccessful": retry, "RetryUntilSuccesful": retry,
    "KeepRunningUntilFailure": keep_running, "RunOnce": run_once, "Timeout": timeout,
    "Delay": delay, "Sleep": sleep, "AlwaysSuccess": always, "AlwaysFailure": always,
    "SubTree": subtree, "SubTreePlus": subtree,
}
