"""The distributed benchmark (``python -m bench --only distributed``) runs: a smoke
test with tiny counts."""

from __future__ import annotations

from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def test_the_benchmark_measures_all_its_figures(monkeypatch: pytest.MonkeyPatch,
                                                capsys: pytest.CaptureFixture[str]) -> None:
    monkeypatch.syspath_prepend(str(ROOT))
    for var in ("RS_BENCH_FLAG", "RS_BENCH_PUTS", "RS_BENCH_ENDPOINT"):
        monkeypatch.delenv(var, raising=False)
    import bench.bench_distributed as bench

    code = bench.main(["--values", "60", "--puts", "300", "--gets", "20", "--kills", "1",
                       "--repeat", "1"])
    out = capsys.readouterr().out
    assert code == 0, out  # the loss was seen under 1 s
    for text in ("values/s", "puts/s", "round trip", "node loss to abort over 1 kills"):
        assert text in out
