"""The cross-check against py_trees: the same tree, the same scripted leaves, run by
py_trees (tick by tick) and by our kernel (the imported RS plan, leaves in Python).

For the nodes both have (Sequence and Selector with and without memory, Parallel with
SuccessOnAll (synchronised) and SuccessOnOne, Inverter, FailureIsSuccess and
SuccessIsFailure as ForceSuccess and ForceFailure), the final status, the tick it comes
at and the leaves' starts and ends, tick by tick, must agree.  Within one tick RS fixes
only the order of what causes what: a tick where two concurrent things happen whose
order matters (see ``helpers.Recorder``) is a *tie* and is not compared (docs/bt.md,
"Ties"); the test counts them and requires most cases to be compared.
"""

from __future__ import annotations

from hypothesis import given, settings

from robotschemas.bt.runtime import Script

from .helpers import by_tick, run_kernel, run_pytrees, trees


def test_kernel_agrees_with_py_trees_on_generated_trees() -> None:
    seen = {"compared": 0, "ties": 0}

    @settings(max_examples=150)
    @given(trees())
    def check(case: tuple) -> None:
        tree, scripts = case
        p_status, p_tick, p_events, ties = run_pytrees(tree, scripts)
        if ties:
            seen["ties"] += 1
            return
        k_status, k_time, k_events = run_kernel(tree, scripts)
        seen["compared"] += 1
        assert (k_status, int(k_time)) == (p_status, p_tick), tree
        assert by_tick(k_events) == by_tick(p_events), tree

    check()
    assert seen["compared"] >= 2 * seen["ties"], seen


def test_a_reactive_sequence_halts_the_running_child() -> None:
    tree = ("seq", False, (("leaf", "C"), ("leaf", "A")))
    scripts = {"C": [Script("success"), Script("success"), Script("failure")],
               "A": [Script("success", 5)]}
    p = run_pytrees(tree, scripts)
    k = run_kernel(tree, scripts)
    assert p[:2] == ("abort", 2) and p[3] == 0
    assert (k[0], int(k[1])) == ("abort", 2)
    assert by_tick(k[2]) == by_tick(p[2]) == [
        (0, [("A", "start"), ("C", "end:success"), ("C", "start")]),
        (1, [("C", "end:success"), ("C", "start")]),
        (2, [("A", "end"), ("C", "end:failure"), ("C", "start")])]


def test_a_tie_is_detected() -> None:
    # the running child would end in the tick where the condition fails
    tree = ("seq", False, (("leaf", "C"), ("leaf", "A")))
    scripts = {"C": [Script("success"), Script("failure")], "A": [Script("success", 1)]}
    assert run_pytrees(tree, scripts)[3] == 1
