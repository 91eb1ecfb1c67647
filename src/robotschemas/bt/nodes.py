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

import math
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING

from ..errors import RSSyntaxError
from .model import Document, Element, NodeModel
from .names import parse_number, rs_literal, rs_name
from .program import LeafSchema, Program

if TYPE_CHECKING:
    from .controls import Library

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


@dataclass(frozen=True)
class Options:
    """What the importer is told (``--models``, ``--controls``, ``--tick-ms``,
    ``--leaf-model``)."""

    tick_ms: float = 100.0
    models: dict[str, NodeModel] = field(default_factory=dict)
    leaf_model: dict[str, str] = field(default_factory=dict)
    controls: dict[str, Library] = field(default_factory=dict)


@dataclass
class Scope:
    """Where a node is being mapped: the prefix of generated names, the enclosing
    subtrees (against recursion), and how a skipped child counts for its parent."""

    prefix: str
    stack: tuple[str, ...]
    neutral: str = "NULL"


def _err(el: Element, message: str) -> RSSyntaxError:
    return RSSyntaxError(message, el.span)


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
        }
        for k in range(2, 7):
            self._handlers[f"Switch{k}"] = self._switch

    # ------------------------------------------------------------------ trees
    def map_all(self) -> Program:
        for tid, root in self.doc.trees.items():
            name = rs_name(tid)
            body = self.node(root, Scope(name, (tid,)))
            self.prog.define_as(name, f"[{body}]", f"{self.doc.file}:"
                                f"{self.doc.tree_spans[tid].line}: <BehaviorTree ID=\"{tid}\">")
            self.prog.trees.append(name)
        self.finish_leaves()
        return self.prog

    # ------------------------------------------------------------------ nodes
    def node(self, el: Element, sc: Scope) -> str:
        """The name of the definition that stands for ``el`` (mapped on the way)."""
        for attr in POST:
            if el.has(attr):
                if attr == "_onHalted":
                    self.prog.warnings.append(
                        f"{el.where}: _onHalted is ignored: a killed RS process runs "
                        "nothing")
        handler = self._handlers.get(el.tag)
        if handler is None:
            if el.tag in self.opts.controls:
                return self._library(el, sc)
            if el.children:
                raise _err(el, f"unknown control node <{el.tag}> (it has children): "
                           "give it in a control library with --controls FILE.rs")
            return self._leaf(el, sc)
        return handler(el, sc)

    def _def(self, el: Element, sc: Scope, body: str, what: str | None = None,
             head: str | None = None) -> str:
        base = f"{sc.prefix}_L{el.span.line}_{rs_name(what or el.tag)}"
        label = el.attr("name")
        shown = f"<{el.tag}" + (f' name="{label}"' if label else "") + ">"
        return self.prog.define(base, body, f"{el.where} {shown}", head)

    def _kids(self, el: Element, sc: Scope, neutral: str = "NULL") -> list[str]:
        inner = replace(sc, neutral=neutral)
        return [self.node(c, inner) for c in el.children]

    def _one_child(self, el: Element, sc: Scope) -> str:
        if len(el.children) != 1:
            raise _err(el, f"<{el.tag}> must have exactly one child, it has "
                       f"{len(el.children)}")
        return self.node(el.children[0], sc)

    def _int(self, el: Element, attr: str, default: int | None = None) -> int:
        text = el.attr(attr)
        if text is None:
            if default is None:
                raise _err(el, f"<{el.tag}> needs the attribute {attr}")
            return default
        value = parse_number(text)
        if not isinstance(value, int):
            raise _err(el, f"<{el.tag}> {attr}=\"{text}\": expected a whole number"
                       + (" (blackboard values are not read here)" if "{" in text else ""))
        return value

    def _units(self, el: Element, attr: str) -> int:
        """A time attribute in milliseconds as whole RS time units (ticks), rounded
        up: ``--tick-ms`` milliseconds per unit."""
        ms = self._int(el, attr)
        if ms < 0:
            raise _err(el, f"<{el.tag}> {attr}=\"{ms}\": must not be negative")
        return math.ceil(ms / self.opts.tick_ms - 1e-9) if ms > 0 else 0

    # ---------------------------------------------------- building blocks
    def cond(self, a: str, x: str, y: str) -> str:
        """A then X, else Y: ``(IN[k]<v> : X) # ((A : OUT[k, 1] : Hang) ; Y)``."""
        k = self.prog.port()
        left = f"IN[{k}]<{k}_v>" if x == "NULL" else f"(IN[{k}]<{k}_v> : {x})"
        return f"{left} # (({a} : OUT[{k}, 1] : {self.prog.hang()}) ; {y})"

    def first_success(self, kids: list[str], last: str = "ABORT") -> str:
        """Each kid in turn until one succeeds (ok); ``last`` when all have failed."""
        k = self.prog.port()
        tries = [f"({c} : OUT[{k}, 1] : {self.prog.hang()})" for c in kids]
        return f"IN[{k}]<{k}_v> # ({' ; '.join([*tries, last])})"

    # ---------------------------------------------------- control nodes
    def _sequence(self, el: Element, sc: Scope) -> str:
        kids = self._kids(el, sc, "NULL")
        if el.tag in ("SequenceWithMemory", "SequenceStar") and len(kids) > 1:
            self.prog.warnings.append(
                f"{el.where}: <{el.tag}>: the memory of the failed child across re-ticks "
                "is not modelled; it behaves as <Sequence>")
        return self._def(el, sc, " : ".join(kids) or "NULL")

    def _fallback(self, el: Element, sc: Scope) -> str:
        kids = self._kids(el, sc, "ABORT")
        body = self.first_success(kids) if kids else "ABORT"
        return self._def(el, sc, body)

    def _reactive_sequence(self, el: Element, sc: Scope) -> str:
        kids = self._kids(el, sc, "NULL")
        if not kids:
            return self._def(el, sc, "NULL")
        parts = [kids[0]]
        for j in range(1, len(kids)):
            loop = self.prog.fresh(f"{sc.prefix}_L{el.span.line}_Recheck")
            self.prog.define_as(loop, f"DELAY[1] ; ({' : '.join([*kids[:j], loop])})",
                                f"{el.where} re-check of children 1..{j} every tick")
            parts.append(f"({kids[j]} # {loop})")
        return self._def(el, sc, " : ".join(parts))

    def _reactive_fallback(self, el: Element, sc: Scope) -> str:
        kids = self._kids(el, sc, "ABORT")
        if not kids:
            return self._def(el, sc, "ABORT")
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
        return self._def(el, sc, self.first_success(racing))

    def _threshold(self, el: Element, attr: str, default: int, n: int) -> int:
        t = self._int(el, attr, default)
        return max(n + t + 1, 0) if t < 0 else t

    def _parallel(self, el: Element, sc: Scope) -> str:
        kids = self._kids(el, sc, "NULL")
        n = len(kids)
        s = self._threshold(el, "success_count", -1, n)
        f = self._threshold(el, "failure_count", 1, n)
        if n < s:
            raise _err(el, f"<Parallel> success_count {s} is more than its {n} children: "
                       "it can never succeed (BehaviorTree.CPP refuses it)")
        if n < f:
            raise _err(el, f"<Parallel> failure_count {f} is more than its {n} children: "
                       "it can never fail (BehaviorTree.CPP refuses it)")
        if s == 0:
            return self._def(el, sc, "NULL")
        if f == 0:
            return self._def(el, sc, "ABORT")
        if f == 1 and s == 1:
            return self._def(el, sc, " # ".join(kids))
        if f == 1:
            ports = [self.prog.port("d") for _ in kids]
            wrapped = [f"({c} : OUT[{p}, 1] : {self.prog.hang()})"
                       for c, p in zip(kids, ports, strict=True)]
            if s == n:
                count = "(" + ", ".join(f"IN[{p}]<{p}_v>" for p in ports) + ")"
            else:
                count = self._counter(el, sc, ports, [], s, 1, n)
            return self._def(el, sc, " # ".join([*wrapped, count]))
        oks = [self.prog.port("s") for _ in kids]
        kos = [self.prog.port("f") for _ in kids]
        wrapped = [self._report(c, o, x) for c, o, x in zip(kids, oks, kos, strict=True)]
        count = self._counter(el, sc, oks, kos, s, f, n)
        return self._def(el, sc, " # ".join([*wrapped, count]))

    def _report(self, child: str, ok: str, ko: str) -> str:
        """``child``, then a report on port ``ok`` or ``ko``; it never ends."""
        return (f"(({child} : OUT[{ok}, 1] : {self.prog.hang()}) ; "
                f"(OUT[{ko}, 1] : {self.prog.hang()}))")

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
        kids = self._kids(el, sc, "NULL")
        n = len(kids)
        f = self._threshold(el, "max_failures", 1, n)
        if n < f:
            raise _err(el, f"<ParallelAll> max_failures {f} is more than its {n} "
                       "children: it can never fail (BehaviorTree.CPP refuses it)")
        if not kids:
            return self._def(el, sc, "NULL" if f > 0 else "ABORT")
        if f == 1:
            return self._def(el, sc, f"({', '.join(kids)})" if n > 1 else kids[0])
        done = "(" + ", ".join(f"({c} ; NULL)" for c in kids) + ")" if n > 1 \
            else f"({kids[0]} ; NULL)"
        if f <= 0:
            return self._def(el, sc, f"{done} ; ABORT")
        oks = [self.prog.port("s") for _ in kids]
        kos = [self.prog.port("f") for _ in kids]
        wrapped = [self._report(c, o, x) for c, o, x in zip(kids, oks, kos, strict=True)]
        count = self._counter(el, sc, oks, kos, 0, f, n, wait_all=True)
        return self._def(el, sc, " # ".join([*wrapped, count]))

    def _if_then_else(self, el: Element, sc: Scope) -> str:
        if len(el.children) not in (2, 3):
            raise _err(el, f"<IfThenElse> must have 2 or 3 children, it has "
                       f"{len(el.children)}")
        kids = self._kids(el, sc, sc.neutral)
        other = kids[2] if len(kids) == 3 else "ABORT"
        return self._def(el, sc, self.cond(kids[0], kids[1], other))

    def _while_do_else(self, el: Element, sc: Scope) -> str:
        if len(el.children) not in (2, 3):
            raise _err(el, f"<WhileDoElse> must have 2 or 3 children, it has "
                       f"{len(el.children)}")
        kids = self._kids(el, sc, sc.neutral)
        cond, do = kids[0], kids[1]
        line = el.span.line
        p = self.prog
        do_phase = p.fresh(f"{sc.prefix}_L{line}_Do")
        else_phase = p.fresh(f"{sc.prefix}_L{line}_Else") if len(kids) == 3 else "ABORT"
        # the condition fails at a tick: the do branch is halted
        lose = p.fresh(f"{sc.prefix}_L{line}_WhileTrue")
        p.define_as(lose, f"DELAY[1] ; ({cond} : {lose})",
                    f"{el.where} the condition at every tick, until it fails")
        if len(kids) == 3:
            inv = p.define(f"{sc.prefix}_L{line}_Not", self.cond(cond, "ABORT", "NULL"),
                           f"{el.where} the condition, inverted")
            gain = p.fresh(f"{sc.prefix}_L{line}_WhileFalse")
            p.define_as(gain, f"DELAY[1] ; ({inv} : {gain})",
                        f"{el.where} the condition at every tick, until it holds")
        phases = [(do_phase, do, lose, else_phase)]
        if len(kids) == 3:
            phases.append((else_phase, kids[2], gain, do_phase))
        for phase, branch, flip, other in phases:
            r = p.port("r")
            race = p.define(f"{sc.prefix}_L{line}_Race",
                            f"IN[{r}]<z> # ({branch} : OUT[{r}, 0] : {p.hang()}) # "
                            f"({flip} ; (OUT[{r}, 1] : {p.hang()}))",
                            f"{el.where} z=0: the branch succeeded, z=1: the condition "
                            "changed", head=" <z>")
            p.define_as(phase, f"{race}<z> : (BtIf[z == 0] # (BtIf[z == 1] : {other}))",
                        f"{el.where} one branch, until the condition changes")
        return self._def(el, sc, self.cond(cond, do_phase, else_phase))

    def _switch(self, el: Element, sc: Scope) -> str:
        n = int(el.tag.removeprefix("Switch"))
        if len(el.children) != n + 1:
            raise _err(el, f"<{el.tag}> must have {n + 1} children ({n} cases and the "
                       f"default), it has {len(el.children)}")
        kids = self._kids(el, sc, sc.neutral)
        variable = el.attr("variable")
        if variable is None:
            raise _err(el, f"<{el.tag}> needs the attribute variable")
        cases = [el.attr(f"case_{i}") for i in range(1, n + 1)]
        if "{" not in variable:
            for i, c in enumerate(cases):
                if c is not None and c == variable:
                    return self._def(el, sc, kids[i])
            return self._def(el, sc, kids[n])
        chooser = self.prog.fresh(f"{sc.prefix}_L{el.span.line}_Case")
        self.prog.leaves[chooser] = LeafSchema(
            chooser, [], "Switch", "abstract", el.span, [f"case: 0..{n}"])
        branches = " # ".join(f"(BtIf[case == {i}] : {kid})" for i, kid in enumerate(kids))
        self.prog.warnings.append(
            f"{el.where}: <{el.tag}> variable=\"{variable}\": the blackboard is not read; "
            "any case may be taken")
        return self._def(el, sc, f"{chooser}<case> : ({branches})")

    # ---------------------------------------------------- decorators
    def _inverter(self, el: Element, sc: Scope) -> str:
        child = self._one_child(el, sc)
        return self._def(el, sc, self.cond(child, "ABORT", "NULL"))

    def _force(self, el: Element, sc: Scope) -> str:
        child = self._one_child(el, sc)
        end = "NULL" if el.tag == "ForceSuccess" else "ABORT"
        return self._def(el, sc, f"{child} ; {end}")

    def _repeat(self, el: Element, sc: Scope) -> str:
        n = self._int(el, "num_cycles")
        child = self._one_child(el, sc)
        if n == -1:
            name = self.prog.fresh(f"{sc.prefix}_L{el.span.line}_Repeat")
            self.prog.define_as(name, f"{child} : {name}", f"{el.where} <Repeat>")
            return name
        if n < -1:
            raise _err(el, f"<Repeat> num_cycles=\"{n}\": expected -1 (forever) or a "
                       "count >= 0")
        return self._def(el, sc, " : ".join([child] * n) or "NULL")

    def _retry(self, el: Element, sc: Scope) -> str:
        n = self._int(el, "num_attempts")
        child = self._one_child(el, sc)
        if n == -1:
            k = self.prog.port()
            loop = self.prog.fresh(f"{sc.prefix}_L{el.span.line}_Attempt")
            self.prog.define_as(loop, f"({child} : OUT[{k}, 1] : {self.prog.hang()}) ; "
                                f"{loop}", f"{el.where} one more attempt")
            return self._def(el, sc, f"IN[{k}]<{k}_v> # {loop}")
        if n < -1:
            raise _err(el, f"<{el.tag}> num_attempts=\"{n}\": expected -1 (forever) or a "
                       "count >= 0")
        return self._def(el, sc, self.first_success([child] * n) if n else "ABORT")

    def _keep_running(self, el: Element, sc: Scope) -> str:
        child = self._one_child(el, sc)
        name = self.prog.fresh(f"{sc.prefix}_L{el.span.line}_KeepRunning")
        self.prog.define_as(name, f"{child} : (DELAY[1] ; {name})",
                            f"{el.where} <KeepRunningUntilFailure>")
        return name

    def _run_once(self, el: Element, sc: Scope) -> str:
        child = self._one_child(el, sc)
        self.prog.warnings.append(
            f"{el.where}: <RunOnce>: its memory across re-ticks is not modelled; the "
            "child runs every time")
        return self._def(el, sc, child)

    def _timeout(self, el: Element, sc: Scope) -> str:
        d = self._units(el, "msec")
        child = self._one_child(el, sc)
        return self._def(el, sc, f"{child} # (DELAY[{d}] : ABORT)" if d else child)

    def _delay(self, el: Element, sc: Scope) -> str:
        d = self._units(el, "delay_msec")
        child = self._one_child(el, sc)
        return self._def(el, sc, f"DELAY[{d}] ; {child}" if d else child)

    # ---------------------------------------------------- actions
    def _sleep(self, el: Element, sc: Scope) -> str:
        d = self._units(el, "msec")
        return self._def(el, sc, f"DELAY[{d}]" if d else "NULL")

    def _always(self, el: Element, sc: Scope) -> str:
        if el.children:
            raise _err(el, f"<{el.tag}> takes no children")
        return self._def(el, sc, "NULL" if el.tag == "AlwaysSuccess" else "ABORT")

    def _subtree(self, el: Element, sc: Scope) -> str:
        tid = el.attr("ID")
        if tid is None:
            raise _err(el, f"<{el.tag}> needs the attribute ID")
        root = self.doc.trees.get(tid)
        if root is None:
            known = ", ".join(self.doc.trees) or "none"
            raise _err(el, f"<SubTree ID=\"{tid}\">: no <BehaviorTree> has that ID "
                       f"(trees: {known})")
        if tid in sc.stack:
            raise _err(el, f"<SubTree ID=\"{tid}\"> includes itself "
                       f"({' -> '.join([*sc.stack, tid])})")
        inner = Scope(f"{sc.prefix}_{rs_name(tid)}", (*sc.stack, tid), sc.neutral)
        body = self.node(root, inner)
        return self._def(el, sc, body, f"SubTree_{tid}")

    # ---------------------------------------------------- leaves
    def _leaf(self, el: Element, sc: Scope) -> str:
        model = self.models.get(el.tag)
        category = (model.category if model else "") or el.category
        name = rs_name(el.tag)
        if name in self.doc.trees or name in (rs_name(t) for t in self.doc.trees):
            raise _err(el, f"<{el.tag}> has the name of a tree: a subtree is written "
                       f"<SubTree ID=\"{el.tag}\"/>")
        ports = [p.name for p in model.ports] if model else []
        given = [k for k, _ in el.attrs if k not in META and not k.startswith("_")]
        if model is not None:
            unknown = [k for k in given if k not in ports]
            if unknown:
                raise _err(el, f"<{el.tag}> has no port '{unknown[0]}' in its model "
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
                    raise _err(el, f"<{el.tag}>: port '{k}' unknown")
                leaf.params.append(rs_name(k))
        defaults = {p.name: p.default for p in model.ports} if model else {}
        values: dict[str, str] = {}
        for k, v in el.attrs:
            if k not in META and not k.startswith("_"):
                values[rs_name(k)] = v
        made = self._def(el, sc, name)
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
        from .controls import expand_control

        return expand_control(self, el, sc)
