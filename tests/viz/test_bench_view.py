"""The view benchmark (``python -m bench --only view``) runs, small."""

from __future__ import annotations

from pathlib import Path

import pytest

from robotschemas.viz.web.browser import browser_missing

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture
def bench(monkeypatch: pytest.MonkeyPatch) -> object:
    monkeypatch.syspath_prepend(str(ROOT))
    import bench.bench_view as module

    return module


def test_the_benchmark_run_has_the_events_asked_for(bench: object) -> None:
    r = bench.make_run(2, 3_000)  # type: ignore[attr-defined]
    assert r.status == "running" and r.reason.startswith("event limit")
    assert 3_000 <= len(r.trace) < 3_100
    assert r.trace.header["time"] > 50  # one value per time unit: time passes


@pytest.mark.skipif(browser_missing() is not None, reason=f"{browser_missing()}")
def test_the_benchmark_measures_in_the_browser(bench: object,
                                               capsys: pytest.CaptureFixture[str]) -> None:
    main = bench.main  # type: ignore[attr-defined]
    code = main(["--sizes", "2000", "--repeat", "1", "--steps", "20", "--picture-upto", "3000"])
    out = capsys.readouterr().out
    assert code == 0, out
    lines = out.splitlines()
    assert lines[1].split() == ["events", "page", "kB", "build", "s", "first", "render",
                                "ms", "timeline", "svg", "kB", "timeline", "s"]
    figures = [float(x.replace(",", "")) for x in lines[2].split()]
    events, size, build, render, svg, picture = figures
    assert 2000 <= events < 2100 and size > 10 and build > 0 and render > 0
    assert svg > 10 and picture > 0
    assert lines[3].startswith(f"scrubbing at {int(events):,} events: ")
    assert lines[3].endswith("target 100 ms: PASS")
