"""Recursion in the kernel: tail calls run in bounded depth, zero-time loops end.

``X = DELAY[1] ; OUT[x, 1] ; X`` unfolds once per time unit.  Once P has ended in
``P ; Q`` and nobody needs its bindings, Q takes the sequence's place, and an instance
whose body has become another instance hands its place over too (keeping its id to end
it): the process tree stays shallow however long the run, so a long run neither
exhausts the stack nor loses its result (it used to end in ``RecursionError``).
"""

from __future__ import annotations

from typing import Any

import pytest

from conftest import campaign_count
from robotschemas.kernel import conforms, run

TAIL = "X = DELAY[1] ; OUT[x, 1] ; X\n"


class _Depth:
    """An observer that measures the process tree when the run stops."""

    def start(self, kernel: Any) -> None:
        self.kernel = kernel

    def stop(self) -> None:
        depth, stack = 0, [(self.kernel.root, 1)]
        while stack:
            p, d = stack.pop()
            depth = max(depth, d)
            stack.extend((c, d + 1) for c in p.children())
        self.depth = depth


def test_a_tail_recursion_runs_in_bounded_depth() -> None:
    shallow, deep = _Depth(), _Depth()
    r = run(TAIL, "X", until=10, observer=shallow)
    r2 = run(TAIL, "X", until=400, observer=deep)
    assert (r2.status, len(r2.outputs)) == ("running", 400)
    assert deep.depth == shallow.depth <= 4
    assert conforms(TAIL, "X", r.trace).conforms
    # every unfolding is an instance: each is created and ends (when the run stops)
    ends = [e for e in r2.trace.events() if e["kind"] == "end" and e["status"] == "stopped"]
    assert len([e for e in ends if e["id"]]) >= 400


@pytest.mark.slow
def test_a_long_tail_recursion_finishes() -> None:
    units = campaign_count(5_000)
    r = run(TAIL, "X", until=units)
    assert (r.status, r.time, len(r.outputs)) == ("running", units, units)


def test_tail_handover_keeps_what_the_context_reads() -> None:
    # P's binding is needed by the context: the sequence keeps its own state
    r = run("port a, b", term="IN[a]<v> ; (DELAY[1] ; OUT[b, 1])", inputs=["a=1@0"])
    assert (r.status, r.bindings) == ("ok", {"v": 1})


def test_zero_time_recursion_ends_abort_in_both_engines() -> None:
    program = "W[n] = DELAY[n] ; W[n]\n"
    r = run(program, term="W[0]")
    assert r.status == "abort" and "restarts itself forever" in r.errors[0]["message"]
    assert conforms(program, None, r.trace, term="W[0]").conforms
