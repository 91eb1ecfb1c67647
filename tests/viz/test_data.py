"""The page's data: the compact encoding of events, finding the program of a trace."""

from __future__ import annotations

import json
from pathlib import Path

from hypothesis import given
from hypothesis import strategies as st

from robotschemas.kernel import Trace
from robotschemas.viz.web.data import FIELDS, Encoder, find_program, run_data, tree_for
from robotschemas.viz.web.page import page_html, trace_data

from .helpers import ROBOTS, decode, example_run, save_example

_values = st.one_of(st.integers(-5, 5), st.floats(-10, 10, allow_nan=False).map(
    lambda x: round(x, 3)), st.booleans(), st.sampled_from(["a", "cup", "</script>", ""]))
_ids = st.integers(1, 40)
_names = st.sampled_from(["a", "b", "Jpos.x", "p"])


def _event(kind: str) -> st.SearchStrategy[dict]:
    fields = {
        "create": dict(id=_ids, name=_names, label=_names, parent=st.none() | _ids,
                       site=st.integers(0, 9), args=st.none() | st.dictionaries(
                           _names, _values, max_size=2)),
        "end": dict(id=_ids, status=st.sampled_from(["ok", "abort", "stopped"]),
                    cause=st.sampled_from(["self", "killed", "error"]),
                    bindings=st.dictionaries(_names, _values, max_size=2)),
        "read": dict(id=_ids, port=_names, value=_values),
        "write": dict(id=_ids, port=_names, value=_values),
        "transfer": dict(via=_names, value=_values, visible=st.booleans()),
        "input": dict(port=_names, value=_values),
        "output": dict(port=_names, value=_values),
        "kill": dict(by=_ids, op=st.sampled_from(["#", "##"]), victims=st.lists(_ids)),
        "error": dict(id=st.integers(0, 9), message=_names, traceback=_names),
        "note": dict(id=_ids, message=_names),
        "stop": dict(status=st.sampled_from(["ok", "stuck"]), reason=_names),
    }[kind]
    return st.fixed_dictionaries({"kind": st.just(kind), "t": st.floats(0, 1e4).map(
        lambda x: round(x, 6)), **fields})


@given(st.lists(st.sampled_from(sorted(FIELDS)).flatmap(_event), max_size=30),
       st.integers(0, 30))
def test_encoding_round_trips_in_batches(events: list[dict], cut: int) -> None:
    # a live run encodes batch after batch with one growing table of values
    enc = Encoder()
    first, extra1 = enc.encode(events[:cut])
    second, extra2 = enc.encode(events[cut:])
    data = {"vals": enc.vals, "ev": first + second, "extra": extra1 + extra2}
    assert decode(data) == [dict(e, t=float(e["t"])) for e in events]
    json.dumps(data, allow_nan=False)  # plain JSON, nothing the page cannot parse


def test_fields_beyond_a_kinds_own_travel_as_extra() -> None:
    # a distributed run names the node of each event
    events = [{"kind": "create", "t": 0, "id": 1, "name": "A", "label": "A", "parent": None,
               "site": 0, "args": None, "node": "arm"},
              {"kind": "stop", "t": 1, "status": "ok", "reason": ""}]
    enc = Encoder()
    flat, extra = enc.encode(events)
    assert extra == [[0, enc.val({"node": "arm"})]]
    assert decode({"vals": enc.vals, "ev": flat, "extra": extra})[0]["node"] == "arm"


def test_the_program_is_found_where_the_trace_says_or_beside_it(tmp_path: Path) -> None:
    path = save_example("machine-25", tmp_path)
    trace = Trace.load(path)
    found = find_program(trace.header, str(path))
    assert found.text is not None and found.note == ""
    # moved: the header's path (relative, from the repository root) is not there, but
    # the file beside the trace is
    header = dict(trace.header, program="elsewhere/machine.rs")
    assert find_program(header, str(path)).note.startswith("the program")
    (tmp_path / "machine.rs").write_text((ROBOTS / "machine.rs").read_text())
    assert find_program(header, str(path)).text is not None


def test_a_changed_program_is_not_used_and_the_page_says_why(tmp_path: Path) -> None:
    _, r = example_run("machine-25")
    changed = tmp_path / "machine.rs"
    changed.write_text((ROBOTS / "machine.rs").read_text() + "\n// edited\n")
    source = find_program(r.trace.header, None, str(changed))
    assert source.text is None and "has changed since the trace was recorded" in source.note
    nodes, note = tree_for(r.trace.header, r.trace.events(), source)
    assert note == source.note
    assert [n.label for n in nodes] == ["Machine25", "Button", "DELAY[t]", "Light"]


def test_page_data_of_a_run() -> None:
    _, r = example_run("machine-25")
    data = trace_data(r.trace)
    assert data["page"] == "run" and data["tree_note"] == ""
    assert data["header"]["status"] == "ok" and len(decode(data)) == len(r.trace)
    assert "cex_nodes" not in data


def test_the_page_embeds_everything_and_escapes_the_data() -> None:
    events = [{"kind": "note", "t": 0, "id": 1, "message": "</script><script>alert(1)"},
              {"kind": "stop", "t": 0, "status": "ok", "reason": ""}]
    trace = Trace({"status": "ok", "program": None, "term": "NULL"}, events=events)
    text = page_html(run_data(trace, []))
    assert text.count("</script>") == 2  # the data block's and the script's own
    assert "<script src" not in text and "<link rel=\"stylesheet\"" not in text
    assert "Content-Security-Policy" in text and "default-src 'none'" in text
    start = text.index('id="rs-data">') + len('id="rs-data">')
    data = json.loads(text[start:text.index("</script>", start)])
    assert decode(data)[0]["message"] == "</script><script>alert(1)"
