"""The blackboard of one tree in RS: the entries the tree's own scripts compute.

An entry is *tracked* when its values can be known: it is written by the tree's
scripts (``Script``, ``SetBlackboard``, post-conditions) only, never by a leaf, and
the values those writes can produce, from the values the entries can have, form a
set of at most :data:`CAP` values.  Tracked entries live in one automaton per tree
(``MainTree_Blackboard``), running beside the tree; every place that evaluates a
script (a *site*) asks it on a port of its own (``bb_q3``) and gets the outcome back on
another (``bb_r3_true``), so a script runs atomically, as in BehaviorTree.CPP.  A site
that touches an entry that is not tracked is *abstract*: any of its outcomes may come
(an automaton that picks one), and the entries it writes are not tracked either.

Examples
--------
>>> from .script import parse_script
>>> b = Board("T")
>>> s1 = b.script_site(parse_script("x := 1"), ("ok", "error"), "t.xml:3:5")
>>> s2 = b.script_site(parse_script("x == 1"), ("true", "false", "error"), "t.xml:4:5")
>>> b.infer()
>>> sorted(b.domains["x"], key=str), b.tracked(s2)
(['(unset)', 1], True)
"""

from __future__ import annotations

import itertools
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from .names import rs_string
from .script import Script, ScriptError, run_script, truthy

__all__ = ["CAP", "UNSET", "Board", "Site"]

#: at most this many values per tracked entry
CAP = 16
#: the value of an entry nothing has written yet
UNSET = "(unset)"

Evaluate = Callable[[dict[str, Any]], tuple[str, dict[str, Any]]]


@dataclass
class Site:
    """A place where the tree evaluates something on the blackboard."""

    index: int
    outcomes: tuple[str, ...]
    reads: tuple[str, ...]
    writes: tuple[str, ...]
    evaluate: Evaluate
    where: str
    name: str = ""  # the definition that holds the site's term
    branches: dict[str, str] = field(default_factory=dict)  # outcome -> RS term


def _literal(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int | float):
        return repr(v)
    return rs_string(str(v))


class Board:
    """The sites and entries of one tree (subtrees included)."""

    def __init__(self, tree: str) -> None:
        self.tree = tree
        self.sites: list[Site] = []
        self.leaf_keys: set[str] = set()
        self.initial: dict[str, Any] = {}
        self.domains: dict[str, set[Any]] = {}
        self._tracked: set[str] = set()

    # -------------------------------------------------------------- sites
    def add(self, outcomes: tuple[str, ...], reads: tuple[str, ...],
            writes: tuple[str, ...], evaluate: Evaluate, where: str) -> Site:
        site = Site(len(self.sites) + 1, outcomes, reads, writes, evaluate, where)
        self.sites.append(site)
        return site

    def script_site(self, script: Script, outcomes: tuple[str, ...], where: str,
                    keys: Callable[[str], str] | None = None,
                    decide: Callable[[Any], str] | None = None) -> Site:
        """A site that runs ``script`` (its entries renamed by ``keys``); its outcome
        is ``decide(value)`` (default: ``"ok"``), or ``"error"`` when it fails."""
        name = keys or (lambda k: k)
        local = {name(k): k for k in (*script.reads, *script.writes)}
        reads = tuple(dict.fromkeys(name(k) for k in script.reads))
        writes = tuple(dict.fromkeys(name(k) for k in script.writes))

        def evaluate(env: dict[str, Any]) -> tuple[str, dict[str, Any]]:
            inner = {local[k]: v for k, v in env.items() if k in local and v != UNSET}
            try:
                after, value = run_script(script, inner)
                outcome = decide(value) if decide is not None else "ok"
            except ScriptError:
                return "error", env
            out = dict(env)
            for k, v in after.items():
                out[name(k)] = v
            return outcome, out

        return self.add(outcomes, reads, writes, evaluate, where)

    # -------------------------------------------------------------- domains
    def infer(self) -> None:
        """Decide which entries are tracked, and their values."""
        known = {k for s in self.sites for k in s.writes} | set(self.initial)
        tracked = known - self.leaf_keys
        while True:
            domains = {k: {self.initial.get(k, UNSET)} for k in tracked}
            dropped: set[str] = set()
            for _ in range(CAP + 2):
                grew = False
                for s in self.sites:
                    keys = (*s.reads, *s.writes)
                    if not set(keys) <= tracked:
                        dropped.update(k for k in s.writes if k in tracked)
                        continue
                    for env in self._envs(s, domains):
                        _, after = s.evaluate(env)
                        for w in s.writes:
                            if w not in after:
                                continue  # the script failed: nothing written
                            v = after[w]
                            if v not in domains[w]:
                                domains[w].add(v)
                                grew = True
                                if len(domains[w]) > CAP:
                                    dropped.add(w)
                if dropped or not grew:
                    break
            if not dropped:
                self.domains = domains
                self._tracked = tracked
                return
            tracked -= dropped

    def _envs(self, s: Site, domains: dict[str, set[Any]]) -> list[dict[str, Any]]:
        keys = list(s.reads)
        values = [sorted(domains[k], key=repr) for k in keys]
        return [dict(zip(keys, combo, strict=True)) for combo in itertools.product(*values)]

    def tracked(self, s: Site) -> bool:
        return set((*s.reads, *s.writes)) <= self._tracked

    @property
    def keys(self) -> list[str]:
        return sorted(self._tracked)

    # -------------------------------------------------------------- RS text
    def site_term(self, s: Site) -> str:
        """The RS term of site ``s``: ask the blackboard, go on by the outcome."""
        branches = [(o, s.branches.get(o, "ABORT")) for o in s.outcomes]
        if self.tracked(s):
            waits = " # ".join(f"(IN[bb_r{s.index}_{o}]<bb_v> : {t})" if t != "NULL"
                               else f"IN[bb_r{s.index}_{o}]<bb_v>" for o, t in branches)
            return f"OUT[bb_q{s.index}, 1] : ({waits})"
        picks = " # ".join(f"(BtIf[pick == {i}] : {t})" if t != "NULL"
                           else f"BtIf[pick == {i}]" for i, (_, t) in enumerate(branches))
        return f"BtPick[{len(branches)}]<pick> : ({picks})"

    def automaton(self, name: str) -> str:
        """The automaton holding the tracked entries, serving the tracked sites."""
        keys = self.keys
        args = {k: f"k{i}" for i, k in enumerate(keys)}
        sites = [s for s in self.sites if self.tracked(s)]
        ins = [f"bb_q{s.index}" for s in sites]
        outs = [f"bb_r{s.index}_{o}" for s in sites for o in s.outcomes]
        state = ", ".join(args[k] for k in keys)
        init = ", ".join(_literal(self.initial.get(k, UNSET)) for k in keys)
        lines = [f"automaton {name}({', '.join(ins)})({', '.join(outs)}) {{",
                 f"    initial bb[{init}]" if keys else "    initial bb"]
        src = f"bb[{state}]" if keys else "bb"
        for s in sites:
            for env in self._envs(s, self.domains):
                outcome, after = s.evaluate(env)
                guard = " and ".join(f"{args[k]} == {_literal(env[k])}" for k in s.reads)
                dst = ", ".join(_literal(after[k]) if k in s.writes and k in after
                                else args[k] for k in keys)
                target = f"bb[{dst}]" if keys else "bb"
                when = f" when {guard}" if guard else ""
                lines.append(f"    {src} -> {target}{when} : bb_q{s.index}?x, "
                             f"bb_r{s.index}_{outcome}!1")
        lines.append("}")
        return "\n".join(lines)


def condition(value: Any) -> str:
    """A condition's outcome from its script's value."""
    try:
        return "true" if truthy(value) else "false"
    except ScriptError:
        return "error"

