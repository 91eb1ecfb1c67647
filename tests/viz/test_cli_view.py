"""``rs view`` and ``rs run --html/--serve``."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

import pytest

from robotschemas.cli.main import main

from .helpers import ROBOTS, decode, save_example
from .test_serve import joined, read_stream


def page_data(path: Path) -> dict:
    text = path.read_text(encoding="utf-8")
    start = text.index('id="rs-data">') + len('id="rs-data">')
    return json.loads(text[start:text.index("</script>", start)])


@pytest.fixture
def plan(tmp_path: Path) -> Path:
    f = tmp_path / "p.rs"
    f.write_text("port a, b\nRelay = IN[a]<v> : OUT[b, v]\nSlow = DELAY[3] ; OUT[b, 1]\n")
    return f


def test_view_writes_the_page_beside_the_trace(tmp_path: Path,
                                               capsys: pytest.CaptureFixture[str]) -> None:
    trace = save_example("machine-25", tmp_path)
    assert main(["view", str(trace)]) == 0
    out = tmp_path / "machine-25.html"
    assert capsys.readouterr().out.startswith(f"wrote {out} (14 events, ")
    data = page_data(out)
    assert data["page"] == "run" and len(decode(data)) == 14
    assert [n["label"] for n in data["tree"]][:2] == ["Machine25", "##"]
    assert main(["view", str(trace), "-o", str(tmp_path / "x.html")]) == 0
    assert (tmp_path / "x.html").read_text() == out.read_text()


def test_run_html_is_the_page_of_its_trace(plan: Path, tmp_path: Path,
                                           capsys: pytest.CaptureFixture[str]) -> None:
    page, trace = tmp_path / "r.html", tmp_path / "r.json"
    assert main(["run", str(plan), "Relay", "--input", "a=1@2", "--html", str(page),
                 "--trace", str(trace)]) == 0
    assert f"wrote page {page}" in capsys.readouterr().out
    assert main(["view", str(trace), "-o", str(tmp_path / "v.html")]) == 0
    assert page_data(page) == page_data(tmp_path / "v.html")
    data = page_data(page)
    assert [n["label"] for n in data["tree"]] == ["Relay", ":", "IN[a]<v>", "OUT[b, v]"]


def test_view_of_a_trace_whose_program_is_gone(plan: Path, tmp_path: Path,
                                               capsys: pytest.CaptureFixture[str]) -> None:
    trace = tmp_path / "r.json"
    assert main(["run", str(plan), "Relay", "--input", "a=1@2", "--trace", str(trace)]) == 0
    plan.unlink()
    assert main(["view", str(trace)]) == 0
    data = page_data(trace.with_suffix(".html"))
    assert data["tree_note"] == f"the program {plan} is not found"
    assert [n["label"] for n in data["tree"]] == ["Relay", "IN[a]<v>", "OUT[b, v]"]


def test_view_errors(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["view", str(tmp_path / "none.json")]) == 2
    assert capsys.readouterr().err == f"rs: error: cannot read {tmp_path / 'none.json'}: " \
        "no such file\n"
    bad = tmp_path / "bad.json"
    bad.write_text('{"format": "other"}')
    assert main(["view", str(bad)]) == 2
    assert "is not a robotschemas trace" in capsys.readouterr().err
    assert main(["view", "a.json", "b.json"]) == 2
    assert capsys.readouterr().err == "rs: error: give one trace file (or FILE NAME with " \
        "--lts)\n"
    assert main(["view", str(bad), "--trace", "x.json"]) == 2
    assert capsys.readouterr().err == "rs: error: -e and --trace go with --lts\n"
    assert main(["view", str(bad), "-o", str(tmp_path / "no" / "such" / "x.html")]) == 2


def test_view_lts_with_a_path(plan: Path, tmp_path: Path,
                              capsys: pytest.CaptureFixture[str]) -> None:
    trace = tmp_path / "r.json"
    assert main(["run", str(plan), "Relay", "--input", "a=1@2", "--trace", str(trace)]) == 0
    capsys.readouterr()
    out = tmp_path / "l.html"
    assert main(["view", str(plan), "Relay", "--lts", "--trace", str(trace), "-o",
                 str(out)]) == 0
    assert capsys.readouterr().out == f"wrote {out} (18 states drawn)\n"
    data = page_data(out)
    assert data["page"] == "lts" and data["notes"] == [f"the path of {trace} (4 labels)"]
    assert [p["label"] for p in data["path"] if p["label"] != "tau"] == [
        "tick", "tick", "a?1", "b!1"]
    assert main(["view", str(plan), "--lts", "-e", "OUT[b, 1] ; NULL", "-o", str(out)]) == 0
    assert main(["view", str(plan), "Relay", "--lts", "--max-drawn", "3", "-o",
                 str(out)]) == 0
    captured = capsys.readouterr()
    assert "nothing drawn" in captured.out and captured.err.startswith("rs: note: the LTS has")
    assert main(["view", str(plan), "Nope", "--lts"]) == 2
    assert "'Nope' is not defined" in capsys.readouterr().err


def test_view_serve_for_a_while(tmp_path: Path) -> None:
    """One real ``rs`` process: ``rs view --serve`` answers on 127.0.0.1, then stops."""
    trace = save_example("alarm", tmp_path)
    rs = Path(sys.executable).with_name("rs")
    proc = subprocess.Popen([str(rs), "view", "--serve", str(trace), "--serve-for", "20"],
                            stdout=subprocess.PIPE, text=True, cwd=ROBOTS.parent.parent)
    try:
        assert proc.stdout is not None
        line = proc.stdout.readline()
        assert line.startswith("serving ") and "(for 20 s; nothing is opened)" in line
        url = line.split(" at ")[1].split(" ")[0]
        assert url.startswith("http://127.0.0.1:")
        with urllib.request.urlopen(url, timeout=10) as r:
            body = r.read().decode()
        assert body.startswith("<!DOCTYPE html>") and '"page":"run"' in body
    finally:
        proc.terminate()
        proc.wait(10)


def test_run_realtime_serve_streams_the_run_live(plan: Path) -> None:
    rs = Path(sys.executable).with_name("rs")
    env = dict(os.environ, PYTHONUNBUFFERED="1")
    proc = subprocess.Popen([str(rs), "run", str(plan), "Slow", "--realtime", "--time-scale",
                             "0.3", "--serve", "--serve-for", "5", "--json"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    began = time.monotonic()
    try:
        assert proc.stdout is not None and proc.stderr is not None
        line = proc.stderr.readline()
        assert line.startswith("rs: serving the run at http://127.0.0.1:")
        assert "(live; then for 5 s after the run; nothing is opened)" in line
        port = int(line.split("http://127.0.0.1:")[1].split("/")[0])
        messages, header = read_stream(port)
        assert time.monotonic() - began > 0.5  # it came while the run went on
        assert header is not None and header["status"] == "ok"
        assert abs(header["time"] - 3) < 0.5  # real time
        kinds = [e["kind"] for e in decode(joined(messages))]
        assert kinds[0] == "create" and kinds[-1] == "stop" and "output" in kinds
        report = json.loads(proc.stdout.read())  # stdout is the run's JSON alone
        assert report["status"] == "ok" and report["outputs"][0]["port"] == "b"
        assert proc.wait(15) == 0
    finally:
        proc.kill()
        proc.wait(10)


def test_the_demo_writes_every_examples_page(tmp_path: Path) -> None:
    from robotschemas.kernel.demo import EXAMPLES, write_pages

    pages, note = write_pages(tmp_path / "view", None, names=["alarm", "machine-24"])
    assert [p.name for p in pages] == ["machine-24.html", "alarm.html"] and note == ""
    data = page_data(pages[1])
    assert data["title"].startswith("Alarm (examples/robots/alarm.rs, seed 0): (37)")
    assert {e.name for e in EXAMPLES} >= {p.stem for p in pages}
