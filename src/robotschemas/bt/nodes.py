"""The mapping: every BehaviorTree.CPP 4 node as an RS term (argued in ``docs/bt.md``).

SUCCESS is ``ok``, FAILURE is ``abort``, RUNNING is an instance still alive; one tick
of the tree is one RS time unit (``--tick-ms`` milliseconds, default 100).  Every tree
node becomes a definition of its own (``MainTree_L12_Fallback``: tree, XML line, node
ID), so no two nodes are ever one SI by Definition 7, and traces name the node.

Two constructions recur:

* **status branch** ``Cond(A, X, Y)`` = ``(IN[k]<v> : X) # ((A : OUT[k, 1] : Hang) ;
  Y)``: when A ends ok it signals on the internal port k and X runs; when A aborts, Y
  runs at once.  This is how an abort leads somewhere else than to an abort (Fallback,
  Inverter, RetryUntilSuccessful, IfThenElse): RS's operators alone cannot (``:``
  propagates an abort, ``;`` forgets the status).
* **re-check loop** ``L = DELAY[1] ; (C : L)``: C again at every tick, for the
  reactive nodes, beside the running child (``child # L``).

The internal ports are connected by name inside each construct and hidden by the
assemblage around each tree (``MainTree = [MainTree_L3_Sequence]``).
"""

from __future__ import annotations

from collections.abc import Callable

from .blackboard import UNSET, Board, condition
from .blocks import (
    Options,
    Scope,
    attr_value,
    children,
    define,
    err,
    first_success,
    int_attr,
    memory_write,
    one_child,
    parse_attr,
    report,
    site_def,
    status_branch,
    units,
)
from .controls import expand_control
from .model import Document, Element
from .names import parse_number, rs_literal, rs_name
from .program import LeafSchema, Program
from .script import Script, ScriptError, run_script

__all__ = ["BUILTIN", "CONTROL", "DECORATOR", "Mapper", "Options", "Scope"]

CONTROL = ("Sequence", "SequenceWithMemory", "SequenceStar", "ReactiveSequence",
           "Fallback", "ReactiveFallback", "Parallel", "ParallelAll", "IfThenElse",
           "WhileDoElse", "Switch2", "Switch3", "Switch4", "Switch5", "Switch6")
DECORATOR = ("Inverter", "ForceSuccess", "ForceFailure", "Repeat", "RetryUntilSuccessful",
             "RetryUntilSuccesful", "KeepRunningUntilFailure", "RunOnce", "Timeout",
             "Delay", "Precondition", "SubTree", "SubTreePlus")
ACTION = ("AlwaysSuccess", "AlwaysFailure", "Sleep", "Script", "ScriptCondition",
          "SetBlackboard", "UnsetBlackboard")
BUILTIN = frozenset(CONTROL + DECORATOR + ACTION)
LEAF_MODELS = ("abstract", "instant", "success", "failure")
#: attributes every node may carry that are not ports
META = ("name", "_description", "_uid", "_fullpath")
PRE = ("_failureIf", "_successIf", "_skipIf", "_while")
POST = ("_onSuccess", "_onFailure", "_post", "_onHalted")


class Mapper:
    """Maps the trees of one document into one :class:`Program`."""

    def __init__(self, doc: Document, options: Options) -> None:
        self.doc = doc
        self.opts = options
        self.models = {**doc.models, **options.models}
        self.prog = Program(doc.file)
        self._pending: list[tuple[int, str, dict[str, str], dict[str, str | None]]] = []
        for tid in doc.trees:
            self.prog.reserve(rs_name(tid))
        self._handlers: dict[str, Callable[[Element, Scope], str]] = {
            "Sequence": self._sequence, "SequenceWithMemory": self._sequence,
            "SequenceStar": self._sequence, "ReactiveSequence": self._reactive_sequence,
            "Fallback": self._fallback, "ReactiveFallback": self._reactive_fallback,
            "Parallel": self._parallel, "ParallelAll": self._parallel_all,
            "IfThenElse": self._if_then_else, "WhileDoElse": self._while_do_else,
            "Inverter": self._inverter, "ForceSuccess": self._force,
            "ForceFailure": self._force, "Repeat": self._repeat,
            "RetryUntilSuccessful": self._retry, "RetryUntilSuccesful": self._retry,
            "KeepRunningUntilFailure": self._keep_running, "RunOnce": self._run_once,
            "Timeout": self._timeout, "Delay": self._delay, "Sleep": self._sleep,
            "AlwaysSuccess": self._always, "AlwaysFailure": self._always,
            "SubTree": self._subtree, "SubTreePlus": self._subtree,
            "Script": self._script, "ScriptCondition": self._script,
            "SetBlackboard": self._set_blackboard, "UnsetBlackboard": self._set_blackboard,
            "Precondition": self._precondition,
        }
        self.board = Board("")
        for k in range(2, 7):
            self._handlers[f"Switch{k}"] = self._switch

    # ------------------------------------------------------------------ trees
    def map_all(self) -> Program:
        for tid, root in self.doc.trees.items():
            name = rs_name(tid)
            self.board = Board(name)
            body = self.node(root, Scope(name, (tid,)))
            if self._finish_board(name):
                body = f"{body} ## {name}_Blackboard"
            self.prog.define_as(name, f"[{body}]", f"{self.doc.file}:"
                                f"{self.doc.tree_spans[tid].line}: <BehaviorTree ID=\"{tid}\">")
            self.prog.trees.append(name)
        self.prog.main = self.doc.main
        self.finish_leaves()
        return self.prog

    def _finish_board(self, tree: str) -> bool:
        """Decide the tree's tracked entries; give every site its term; whether the
        tree needs its blackboard automaton."""
        board = self.board
        board.infer()
        for s in board.sites:
            self.prog.set_body(s.name, board.site_term(s))
            if not board.tracked(s):
                self.prog.warnings.append(
                    f"{s.where}: a blackboard entry of this script has values not known "
                    "here (a leaf or the application sets it, or it takes more than "
                    "16 values): the script is abstract, any outcome may come")
        if not any(board.tracked(s) for s in board.sites):
            return False
        self.prog.automata.append(board.automaton(f"{tree}_Blackboard"))
        self.prog.reserve(f"{tree}_Blackboard")
        return True

    # ------------------------------------------------------------------ nodes
    def node(self, el: Element, sc: Scope) -> str:
        """The name of the definition that stands for ``el`` (mapped on the way),
        with its pre- and post-conditions."""
        name = self._node(el, sc)
        if any(el.has(a) for a in POST):
            name = self._post(el, sc, name)
        if any(el.has(a) for a in PRE):
            name = self._pre(el, sc, name)
        return name

    def _pre(self, el: Element, sc: Scope, name: str) -> str:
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
            watch = self.prog.fresh(f"{sc.prefix}_L{el.span.line}_While")
            site = self.board.script_site(parse_attr(el, "_while"),
                                          ("true", "false", "error"), el.where, sc.entry,
                                          condition)
            check = site_def(self, el, sc, site, {"true": "NULL"}, "WhileCheck")
            self.prog.define_as(watch, f"DELAY[1] ; ({check} : {watch})",
                                f"{el.where} _while at every tick")
            body = self.prog.define(f"{sc.prefix}_L{el.span.line}_Guarded",
                                    f"{name} # ({watch} ; {sc.neutral})",
                                    f"{el.where} halted when _while fails")
        site = self.board.add(("fail", "succeed", "skip", "run", "error"), reads, (),
                              evaluate, el.where)
        return site_def(self, el, sc, site, {"fail": "ABORT", "succeed": "NULL",
                                         "skip": sc.neutral, "run": body}, "Pre")

    def _post(self, el: Element, sc: Scope, name: str) -> str:
        """``_onSuccess`` / ``_onFailure``, then ``_post``, when the node ends."""
        if el.has("_onHalted"):
            self.prog.warnings.append(f"{el.where}: _onHalted is ignored: a killed RS "
                                      "process runs nothing")

        def run(attrs: tuple[str, ...], end: str) -> str:
            steps = []
            for a in attrs:
                if el.has(a):
                    site = self.board.script_site(parse_attr(el, a), ("ok", "error"),
                                                  el.where, sc.entry)
                    steps.append(site_def(self, el, sc, site, {"ok": "NULL", "error": "NULL"},
                                            a.strip("_").capitalize()))
            return " ; ".join([*steps, end])

        ok = run(("_onSuccess", "_post"), "NULL")
        ko = run(("_onFailure", "_post"), "ABORT")
        if ok == "NULL" and ko == "ABORT":
            return name
        return self.prog.define(f"{sc.prefix}_L{el.span.line}_Post",
                                status_branch(self.prog, name, f"({ok})", f"({ko})"),
                                f"{el.where} post-conditions")

    def _node(self, el: Element, sc: Scope) -> str:
        handler = self._handlers.get(el.tag)
        if handler is None:
            if el.tag in self.opts.controls:
                return self._library(el, sc)
            if el.children:
                raise err(el, f"unknown control node <{el.tag}> (it has children): "
                           "give it in a control library with --controls FILE.rs")
            return self._leaf(el, sc)
        return handler(el, sc)

    # ---------------------------------------------------- control nodes
    def _sequence(self, el: Element, sc: Scope) -> str:
        kids = children(self, el, sc, "NULL")
        if el.tag not in ("SequenceWithMemory", "SequenceStar") or len(kids) < 2:
            return define(self, el, sc, " : ".join(kids) or "NULL")
        # the index of the failed child survives until the sequence succeeds: a hidden
        # blackboard entry; started again, the sequence goes on from that child
        key = f"(index of {sc.prefix}_L{el.span.line})"
        n = len(kids)
        self.board.initial[key] = 0
        line = el.span.line
        starts = [self.prog.fresh(f"{sc.prefix}_L{line}_From{i + 1}") for i in range(n)]
        done = memory_write(self, el, sc, key, 0, "Done")
        for i in range(n):
            fail = memory_write(self, el, sc, key, i, f"Failed{i + 1}")
            nxt = starts[i + 1] if i + 1 < n else done
            self.prog.define_as(starts[i],
                                status_branch(self.prog, kids[i], nxt, f"{fail} : ABORT"),
                                f"{el.where} from child {i + 1} on")

        def evaluate(env: dict[str, object]) -> tuple[str, dict[str, object]]:
            return f"from{env.get(key, 0)}", env

        site = self.board.add(tuple(f"from{i}" for i in range(n)), (key,), (), evaluate,
                              el.where)
        self.board.leaf_keys.discard(key)
        start = site_def(self, el, sc, site, {f"from{i}": starts[i] for i in range(n)},
                           "Resume")
        return define(self, el, sc, start)

    def _fallback(self, el: Element, sc: Scope) -> str:
        kids = children(self, el, sc, "ABORT")
        body = first_success(self.prog, kids) if kids else "ABORT"
        return define(self, el, sc, body)

    def _reactive_sequence(self, el: Element, sc: Scope) -> str:
        kids = children(self, el, sc, "NULL")
        if not kids:
            return define(self, el, sc, "NULL")
        parts = [kids[0]]
        for j in range(1, len(kids)):
            loop = self.prog.fresh(f"{sc.prefix}_L{el.span.line}_Recheck")
            self.prog.define_as(loop, f"DELAY[1] ; ({' : '.join([*kids[:j], loop])})",
                                f"{el.where} re-check of children 1..{j} every tick")
            parts.append(f"({kids[j]} # {loop})")
        return define(self, el, sc, " : ".join(parts))

    def _reactive_fallback(self, el: Element, sc: Scope) -> str:
        kids = children(self, el, sc, "ABORT")
        if not kids:
            return define(self, el, sc, "ABORT")
        racing = [kids[0]]
        for j in range(1, len(kids)):
            loop = self.prog.fresh(f"{sc.prefix}_L{el.span.line}_Recheck")
            k = self.prog.port()
            tries = [f"({c} : OUT[{k}, 1] : {self.prog.hang()})" for c in kids[:j]]
            self.prog.define_as(loop, f"DELAY[1] ; {' ; '.join([*tries, loop])}",
                                f"{el.where} re-check of children 1..{j} every tick")
            watch = self.prog.define(f"{sc.prefix}_L{el.span.line}_Watch",
                                     f"IN[{k}]<{k}_v> # {loop}",
                                     f"{el.where} ends ok when a child 1..{j} succeeds")
            racing.append(f"({kids[j]} # {watch})")
        return define(self, el, sc, first_success(self.prog, racing))

    def _threshold(self, el: Element, attr: str, default: int, n: int) -> int:
        t = int_attr(el, attr, default)
        return max(n + t + 1, 0) if t < 0 else t

    def _parallel(self, el: Element, sc: Scope) -> str:
        kids = children(self, el, sc, "NULL")
        n = len(kids)
        s = self._threshold(el, "success_count", -1, n)
        f = self._threshold(el, "failure_count", 1, n)
        if n < s:
            raise err(el, f"<Parallel> success_count {s} is more than its {n} children: "
                       "it can never succeed (BehaviorTree.CPP refuses it)")
        if n < f:
            raise err(el, f"<Parallel> failure_count {f} is more than its {n} children: "
                       "it can never fail (BehaviorTree.CPP refuses it)")
        if s == 0:
            return define(self, el, sc, "NULL")
        if f == 0:
            return define(self, el, sc, "ABORT")
        if f == 1 and s == 1:
            return define(self, el, sc, " # ".join(kids))
        if f == 1:
            ports = [self.prog.port("d") for _ in kids]
            wrapped = [f"({c} : OUT[{p}, 1] : {self.prog.hang()})"
                       for c, p in zip(kids, ports, strict=True)]
            if s == n:
                count = "(" + ", ".join(f"IN[{p}]<{p}_v>" for p in ports) + ")"
            else:
                count = self._counter(el, sc, ports, [], s, 1, n)
            return define(self, el, sc, " # ".join([*wrapped, count]))
        oks = [self.prog.port("s") for _ in kids]
        kos = [self.prog.port("f") for _ in kids]
        wrapped = [report(self.prog, c, o, x) for c, o, x in zip(kids, oks, kos, strict=True)]
        count = self._counter(el, sc, oks, kos, s, f, n)
        return define(self, el, sc, " # ".join([*wrapped, count]))

    def _counter(self, el: Element, sc: Scope, oks: list[str], kos: list[str], s: int,
                 f: int, n: int, wait_all: bool = False) -> str:
        """An automaton that counts the children's reports: ok at ``s`` successes,
        abort at ``f`` failures or when ``s`` successes are no longer possible (or,
        ``wait_all``: when all have reported, abort iff ``f`` or more failed)."""
        name = self.prog.fresh(f"{sc.prefix}_L{el.span.line}_Count")
        ins = ", ".join([*oks, *kos])
        lines = [f"automaton {name}({ins})() {{", "    initial c[0, 0]", "    ok yes",
                 "    abort no"]
        for p in oks:
            if wait_all:
                lines.append(f"    c[a, b] -> c[a + 1, b] when a + b + 1 < {n} : {p}?x")
                lines.append(f"    c[a, b] -> yes when a + b + 1 >= {n} and b < {f} : {p}?x")
                lines.append(f"    c[a, b] -> no when a + b + 1 >= {n} and b >= {f} : {p}?x")
            else:
                lines.append(f"    c[a, b] -> c[a + 1, b] when a + 1 < {s} : {p}?x")
                lines.append(f"    c[a, b] -> yes when a + 1 >= {s} : {p}?x")
        for p in kos:
            if wait_all:
                lines.append(f"    c[a, b] -> c[a, b + 1] when a + b + 1 < {n} : {p}?x")
                lines.append(f"    c[a, b] -> yes when a + b + 1 >= {n} and b + 1 < {f} "
                             f": {p}?x")
                lines.append(f"    c[a, b] -> no when a + b + 1 >= {n} and b + 1 >= {f} "
                             f": {p}?x")
            else:
                lines.append(f"    c[a, b] -> c[a, b + 1] when b + 1 < {f} and "
                             f"{n} - (b + 1) >= {s} : {p}?x")
                lines.append(f"    c[a, b] -> no when b + 1 >= {f} or {n} - (b + 1) < {s} "
                             f": {p}?x")
        lines.append("}")
        self.prog.automata.append("\n".join(lines))
        return name

    def _parallel_all(self, el: Element, sc: Scope) -> str:
        kids = children(self, el, sc, "NULL")
        n = len(kids)
        f = self._threshold(el, "max_failures", 1, n)
        if n < f:
            raise err(el, f"<ParallelAll> max_failures {f} is more than its {n} "
                       "children: it can never fail (BehaviorTree.CPP refuses it)")
        if not kids:
            return define(self, el, sc, "NULL" if f > 0 else "ABORT")
        if f == 1:
            return define(self, el, sc, f"({', '.join(kids)})" if n > 1 else kids[0])
        done = "(" + ", ".join(f"({c} ; NULL)" for c in kids) + ")" if n > 1 \
            else f"({kids[0]} ; NULL)"
        if f <= 0:
            return define(self, el, sc, f"{done} ; ABORT")
        oks = [self.prog.port("s") for _ in kids]
        kos = [self.prog.port("f") for _ in kids]
        wrapped = [report(self.prog, c, o, x) for c, o, x in zip(kids, oks, kos, strict=True)]
        count = self._counter(el, sc, oks, kos, 0, f, n, wait_all=True)
        return define(self, el, sc, " # ".join([*wrapped, count]))

    def _if_then_else(self, el: Element, sc: Scope) -> str:
        if len(el.children) not in (2, 3):
            raise err(el, f"<IfThenElse> must have 2 or 3 children, it has "
                       f"{len(el.children)}")
        kids = children(self, el, sc, sc.neutral)
        other = kids[2] if len(kids) == 3 else "ABORT"
        return define(self, el, sc, status_branch(self.prog, kids[0], kids[1], other))

    def _while_do_else(self, el: Element, sc: Scope) -> str:
        """The condition at every tick: while it holds the do branch runs, else the
        else branch; when it changes, the running branch is halted and the other one
        starts afresh.  The branches report their end on two ports (read at the top,
        so that the phases follow each other in tail position: finitely many states)."""
        if len(el.children) not in (2, 3):
            raise err(el, f"<WhileDoElse> must have 2 or 3 children, it has "
                       f"{len(el.children)}")
        kids = children(self, el, sc, sc.neutral)
        cond, do = kids[0], kids[1]
        line = el.span.line
        p = self.prog
        ok, ko = p.port("ok"), p.port("ko")
        holds = p.fresh(f"{sc.prefix}_L{line}_WhileTrue")
        p.define_as(holds, f"DELAY[1] ; ({cond} : {holds})",
                    f"{el.where} the condition at every tick, until it fails")
        do_phase = p.define(f"{sc.prefix}_L{line}_Do",
                            f"{report(self.prog, do, ok, ko)} # ({holds} ; NULL)",
                            f"{el.where} the do branch, until the condition fails")
        if len(kids) == 3:
            inv = p.define(f"{sc.prefix}_L{line}_Not", status_branch(p, cond, "ABORT", "NULL"),
                           f"{el.where} the condition, inverted")
            fails = p.fresh(f"{sc.prefix}_L{line}_WhileFalse")
            p.define_as(fails, f"DELAY[1] ; ({inv} : {fails})",
                        f"{el.where} the condition at every tick, until it holds")
            else_phase = p.define(f"{sc.prefix}_L{line}_Else",
                                  f"{report(self.prog, kids[2], ok, ko)} # ({fails} ; NULL)",
                                  f"{el.where} the else branch, until the condition holds")
        else:
            else_phase = p.define(f"{sc.prefix}_L{line}_Else",
                                  f"OUT[{ko}, 1] : {p.hang()}",
                                  f"{el.where} no else branch: failure")
        loop_do = p.fresh(f"{sc.prefix}_L{line}_FromDo")
        loop_else = p.fresh(f"{sc.prefix}_L{line}_FromElse")
        p.define_as(loop_do, f"{do_phase} ; {loop_else}", f"{el.where} do, then else, ...")
        p.define_as(loop_else, f"{else_phase} ; {loop_do}", f"{el.where} else, then do, ...")
        start = status_branch(self.prog, cond, loop_do, loop_else)
        return define(self, el, sc, f"IN[{ok}]<{ok}_v> # (IN[{ko}]<{ko}_v> : ABORT) # "
                         f"({start})")

    def _switch(self, el: Element, sc: Scope) -> str:
        n = int(el.tag.removeprefix("Switch"))
        if len(el.children) != n + 1:
            raise err(el, f"<{el.tag}> must have {n + 1} children ({n} cases and the "
                       f"default), it has {len(el.children)}")
        kids = children(self, el, sc, sc.neutral)
        variable = el.attr("variable")
        if variable is None:
            raise err(el, f"<{el.tag}> needs the attribute variable")
        cases = [el.attr(f"case_{i}") for i in range(1, n + 1)]
        if "{" not in variable:
            for i, c in enumerate(cases):
                if c is not None and c == variable:
                    return define(self, el, sc, kids[i])
            return define(self, el, sc, kids[n])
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

        site = self.board.add(tuple(f"case{i}" for i in range(n + 1)), (key,), (),
                              evaluate, el.where)
        return define(self, el, sc, site_def(self, el, sc, site, {f"case{i}": k for i, k in
                                                           enumerate(kids)}, "Case"))

    # ---------------------------------------------------- decorators
    def _inverter(self, el: Element, sc: Scope) -> str:
        child = one_child(self, el, sc)
        return define(self, el, sc, status_branch(self.prog, child, "ABORT", "NULL"))

    def _force(self, el: Element, sc: Scope) -> str:
        child = one_child(self, el, sc)
        end = "NULL" if el.tag == "ForceSuccess" else "ABORT"
        return define(self, el, sc, f"{child} ; {end}")

    def _repeat(self, el: Element, sc: Scope) -> str:
        n = int_attr(el, "num_cycles")
        child = one_child(self, el, sc)
        if n == -1:
            name = self.prog.fresh(f"{sc.prefix}_L{el.span.line}_Repeat")
            self.prog.define_as(name, f"{child} : {name}", f"{el.where} <Repeat>")
            return name
        if n < -1:
            raise err(el, f"<Repeat> num_cycles=\"{n}\": expected -1 (forever) or a "
                       "count >= 0")
        return define(self, el, sc, " : ".join([child] * n) or "NULL")

    def _retry(self, el: Element, sc: Scope) -> str:
        n = int_attr(el, "num_attempts")
        child = one_child(self, el, sc)
        if n == -1:
            k = self.prog.port()
            loop = self.prog.fresh(f"{sc.prefix}_L{el.span.line}_Attempt")
            self.prog.define_as(loop, f"({child} : OUT[{k}, 1] : {self.prog.hang()}) ; "
                                f"{loop}", f"{el.where} one more attempt")
            return define(self, el, sc, f"IN[{k}]<{k}_v> # {loop}")
        if n < -1:
            raise err(el, f"<{el.tag}> num_attempts=\"{n}\": expected -1 (forever) or a "
                       "count >= 0")
        return define(self, el, sc, first_success(self.prog, [child] * n) if n else "ABORT")

    def _keep_running(self, el: Element, sc: Scope) -> str:
        child = one_child(self, el, sc)
        name = self.prog.fresh(f"{sc.prefix}_L{el.span.line}_KeepRunning")
        self.prog.define_as(name, f"{child} : (DELAY[1] ; {name})",
                            f"{el.where} <KeepRunningUntilFailure>")
        return name

    def _run_once(self, el: Element, sc: Scope) -> str:
        child = one_child(self, el, sc)
        skip = (el.attr("then_skip", "true") or "true").strip().lower() != "false"
        key = f"(run once {sc.prefix}_L{el.span.line})"
        self.board.initial[key] = "never"
        ok = memory_write(self, el, sc, key, "ok", "RanOk")
        ko = memory_write(self, el, sc, key, "failed", "RanFailed")
        first = self.prog.define(f"{sc.prefix}_L{el.span.line}_First",
                                 status_branch(self.prog, child, ok, f"{ko} : ABORT"),
                                 f"{el.where} the one run")

        def evaluate(env: dict[str, object]) -> tuple[str, dict[str, object]]:
            return str(env.get(key, "never")), env

        site = self.board.add(("never", "ok", "failed"), (key,), (), evaluate, el.where)
        later = {"ok": sc.neutral if skip else "NULL",
                 "failed": sc.neutral if skip else "ABORT"}
        return define(self, el, sc, site_def(self, el, sc, site, {"never": first, **later},
                                            "Once"))

    def _timeout(self, el: Element, sc: Scope) -> str:
        d = units(self, el, "msec")
        child = one_child(self, el, sc)
        return define(self, el, sc, f"{child} # (DELAY[{d}] : ABORT)" if d else child)

    def _delay(self, el: Element, sc: Scope) -> str:
        d = units(self, el, "delay_msec")
        child = one_child(self, el, sc)
        return define(self, el, sc, f"DELAY[{d}] ; {child}" if d else child)

    # ---------------------------------------------------- actions
    def _sleep(self, el: Element, sc: Scope) -> str:
        d = units(self, el, "msec")
        return define(self, el, sc, f"DELAY[{d}]" if d else "NULL")

    def _always(self, el: Element, sc: Scope) -> str:
        if el.children:
            raise err(el, f"<{el.tag}> takes no children")
        return define(self, el, sc, "NULL" if el.tag == "AlwaysSuccess" else "ABORT")

    def _subtree(self, el: Element, sc: Scope) -> str:
        tid = el.attr("ID")
        if tid is None:
            raise err(el, f"<{el.tag}> needs the attribute ID")
        root = self.doc.trees.get(tid)
        if root is None:
            known = ", ".join(self.doc.trees) or "none"
            raise err(el, f"<SubTree ID=\"{tid}\">: no <BehaviorTree> has that ID "
                       f"(trees: {known})")
        if tid in sc.stack:
            raise err(el, f"<SubTree ID=\"{tid}\"> includes itself "
                       f"({' -> '.join([*sc.stack, tid])})")
        keys: dict[str, str] = {}
        auto = (el.attr("_autoremap", "false") or "").strip().lower() == "true"
        prefix = self.prog.fresh(f"{sc.prefix}_{rs_name(tid)}")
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
                self.board.initial[keys[k]] = attr_value(v)
        inner = Scope(prefix, (*sc.stack, tid), sc.neutral, keys, sc, auto, prefix)
        body = self.node(root, inner)
        return define(self, el, sc, body, f"SubTree_{tid}")

    # ---------------------------------------------------- blackboard actions
    def _script(self, el: Element, sc: Scope) -> str:
        script = parse_attr(el, "code")
        if el.tag == "Script":
            site = self.board.script_site(script, ("ok", "error"), el.where, sc.entry)
            return site_def(self, el, sc, site, {"ok": "NULL"}, "Script")
        site = self.board.script_site(script, ("true", "false", "error"), el.where,
                                      sc.entry, condition)
        return site_def(self, el, sc, site, {"true": "NULL"}, "ScriptCondition")

    def _set_blackboard(self, el: Element, sc: Scope) -> str:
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
        site = self.board.script_site(script, ("ok", "error"), el.where, sc.entry)
        return site_def(self, el, sc, site, {"ok": "NULL"}, el.tag)

    def _precondition(self, el: Element, sc: Scope) -> str:
        child = one_child(self, el, sc)
        script = parse_attr(el, "if")
        otherwise = (el.attr("else", "FAILURE") or "FAILURE").strip().upper()
        if otherwise not in ("SUCCESS", "FAILURE", "SKIPPED", "RUNNING"):
            raise err(el, f"<Precondition> else=\"{otherwise}\": expected SUCCESS, "
                       "FAILURE, SKIPPED or RUNNING")
        site = self.board.script_site(script, ("true", "false", "error"), el.where,
                                      sc.entry, condition)
        if otherwise == "RUNNING":  # wait: the condition again at every tick
            k = self.prog.port()
            check = site_def(self, el, sc, site, {"true": "NULL"}, "If")
            loop = self.prog.fresh(f"{sc.prefix}_L{el.span.line}_Wait")
            self.prog.define_as(loop, f"({check} : OUT[{k}, 1] : {self.prog.hang()}) ; "
                                f"DELAY[1] ; {loop}", f"{el.where} until the condition holds")
            return define(self, el, sc, f"(IN[{k}]<{k}_v> # {loop}) : {child}")
        status = {"SUCCESS": "NULL", "FAILURE": "ABORT", "SKIPPED": sc.neutral}[otherwise]
        return site_def(self, el, sc, site, {"true": child, "false": status}, "If")

    # ---------------------------------------------------- leaves
    def _leaf(self, el: Element, sc: Scope) -> str:
        model = self.models.get(el.tag)
        category = (model.category if model else "") or el.category
        name = rs_name(el.tag)
        if name in self.doc.trees or name in (rs_name(t) for t in self.doc.trees):
            raise err(el, f"<{el.tag}> has the name of a tree: a subtree is written "
                       f"<SubTree ID=\"{el.tag}\"/>")
        ports = [p.name for p in model.ports] if model else []
        given = [k for k, _ in el.attrs if k not in META and not k.startswith("_")]
        if model is not None:
            unknown = [k for k in given if k not in ports]
            if unknown:
                raise err(el, f"<{el.tag}> has no port '{unknown[0]}' in its model "
                           f"(ports: {', '.join(ports) or 'none'})")
        leaf = self.prog.leaves.get(name)
        if leaf is None:
            how = self._leaf_model(el.tag, category)
            self.prog.reserve(name)
            leaf = LeafSchema(name, [rs_name(p) for p in ports], category, how, el.span)
            self.prog.leaves[name] = leaf
        for k in given:
            if rs_name(k) not in leaf.params:
                if model is not None:
                    raise err(el, f"<{el.tag}>: port '{k}' unknown")
                leaf.params.append(rs_name(k))
        defaults = {p.name: p.default for p in model.ports} if model else {}
        values: dict[str, str] = {}
        for k, v in el.attrs:
            if k not in META and not k.startswith("_"):
                values[rs_name(k)] = sc.text(v)
                if values[rs_name(k)] != v or "{" in v:
                    ref = values[rs_name(k)].strip()
                    if ref.startswith("{") and ref.endswith("}"):
                        self.board.leaf_keys.add(ref[1:-1])
        made = define(self, el, sc, name)
        self._pending.append((len(self.prog.defs) - 1, name, values, defaults))
        return made

    def finish_leaves(self) -> None:
        """Fill in the leaves' arguments, now that every leaf's parameters are known
        (a leaf's parameters are the ports of all its occurrences, without a model):
        a port an occurrence does not give is the model's default, or ``""``."""
        for index, name, values, defaults in self._pending:
            leaf = self.prog.leaves[name]
            args = []
            for p in leaf.params:
                value = values.get(p)
                if value is None:
                    value = next((v for k, v in defaults.items() if rs_name(k) == p), None)
                args.append(f"{p} = {rs_literal(value or '')}")
            head, _, comment = self.prog.defs[index]
            self.prog.defs[index] = (head, f"{name}[{', '.join(args)}]" if args else name,
                                     comment)
        self._pending = []

    def _leaf_model(self, tag: str, category: str) -> str:
        lm = self.opts.leaf_model
        how = lm.get(tag) or lm.get(category.lower() if category else "action") \
            or lm.get("leaf") or "abstract"
        return how

    def _library(self, el: Element, sc: Scope) -> str:
        return expand_control(self, el, sc)
