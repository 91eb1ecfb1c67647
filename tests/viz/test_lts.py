"""The LTS page: drawing bounds, minimisation, and the path of a trace."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from robotschemas.kernel import Trace, conforms, run, trace_labels
from robotschemas.loader import explore_definition
from robotschemas.semantics.lts import TAU
from robotschemas.viz.web.lts import lts_data, path_through

from .helpers import lasso

RELAY = "port a: 0..2, b: 0..2\nRelay = IN[a]<v> :; OUT[b, v]"


def check_path(lts: object, path: list, labels: list[str], observable: bool) -> None:
    """``path`` is a walk of ``lts`` from its start whose labels are ``labels``."""
    edges = set(lts.transitions())  # type: ignore[attr-defined]
    assert all(step in edges for step in path)
    assert [s for s, _, _ in path[1:]] == [d for _, _, d in path[:-1]]
    assert not path or path[0][0] == lts.initial  # type: ignore[attr-defined]
    got = [x for _, x, _ in path]
    assert ([x for x in got if x != TAU] if observable else got) == labels


@settings(max_examples=25)
@given(st.lists(st.tuples(st.integers(0, 2), st.integers(0, 3)), max_size=4),
       st.booleans())
def test_the_path_of_a_run_agrees_with_rs_conform(inputs: list, tamper: bool) -> None:
    times = sorted({t for _, t in inputs})
    script = [f"a={v}@{t}" for (v, _), t in zip(inputs, times, strict=False)]
    r = run(RELAY, "Relay", inputs=script, until=(times[-1] + 1) if times else 1)
    trace = r.trace
    if tamper:  # the run's outputs edited: it is no behaviour any more
        events = [dict(e, value=(e["value"] + 1) % 3) if e["kind"] == "output" else e
                  for e in trace.events()]
        trace = Trace(trace.header, events=events)
    lts = explore_definition(RELAY, "Relay").lts
    steps, status, _ = trace_labels(trace)
    labels = [s.label for s in steps]
    path, note = path_through(lts, labels, observable=True,
                              status="running" if status in ("running", "stuck") else status)
    verdict = conforms(RELAY, "Relay", trace).conforms
    assert (path is not None) == verdict, note
    if path is not None:
        check_path(lts, path, labels, observable=True)
    else:
        assert note.startswith("the trace is not a path of this LTS")


def test_a_counterexample_is_followed_step_by_step() -> None:
    program = "port button, ring\n" + (
        "Ring = [IN[button]<b> # (DELAY[2] ; OUT[ring, 1])] :; NULL\n")
    labels, start = lasso(program, "Ring")
    lts = explore_definition(program, "Ring").lts
    path, note = path_through(lts, labels, observable=False)
    assert note == "" and path is not None
    check_path(lts, path, labels, observable=False)
    assert path[-1][2] == path[start][0]  # the cycle comes back to where it began


def test_small_plans_are_drawn_as_they_are() -> None:
    exp = explore_definition(RELAY, "Relay")
    data = lts_data(exp, "relay")
    assert data["lts"] is not None and not data["lts"]["minimised"]
    assert len(data["lts"]["states"]) == exp.lts.num_states
    labels = sorted(x for e in data["lts"]["edges"] for x in e["labels"])
    assert labels == sorted(label for _, label, _ in exp.lts.transitions())


def test_past_the_bound_the_minimised_lts_is_drawn_with_the_path_through_it() -> None:
    exp = explore_definition(RELAY, "Relay")
    steps, _, _ = trace_labels(run(RELAY, "Relay", inputs=["a=1@1"], until=2).trace)
    path, _ = path_through(exp.lts, [s.label for s in steps], observable=True,
                           status="running")
    assert path is not None
    data = lts_data(exp, "relay", max_drawn=exp.lts.num_states - 1, path=path)
    drawn = data["lts"]
    assert drawn["minimised"] and len(drawn["states"]) < exp.lts.num_states
    # the relay is strongly minimal already: branching bisimilarity folds its tau steps
    assert "minimised modulo branching bisimilarity" in data["notes"][0]
    assert [p["label"] for p in data["path"] if p["label"] != TAU] == [
        s.label for s in steps]
    # the path, through the classes, is a walk of the drawn graph
    edges = drawn["edges"]
    for a, b in zip(data["path"], data["path"][1:], strict=False):
        assert a["d"] == b["s"]
    for p in data["path"]:
        e = edges[p["e"]]
        assert (e["s"], e["d"]) == (p["s"], p["d"]) and p["label"] in e["labels"]


def test_too_large_even_minimised_gives_a_message() -> None:
    exp = explore_definition(RELAY, "Relay")
    data = lts_data(exp, "relay", max_drawn=2)
    assert data["lts"] is None
    assert data["message"].startswith(f"the LTS has {exp.lts.num_states} states")
