"""The startup benchmark (``python -m bench --only startup``) runs and prints its figures."""

from __future__ import annotations

from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def test_main_prints_the_figures(monkeypatch: pytest.MonkeyPatch,
                                 capsys: pytest.CaptureFixture[str]) -> None:
    monkeypatch.syspath_prepend(str(ROOT))
    import bench.bench_startup as bench

    assert bench.main(["--repeat", "1", "--target", "60"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0].startswith("startup benchmark: process start to exit, median of 1")
    assert [line.split()[0] for line in out[1:5]] == ["python", "everything,", "rs", "rs"]
    assert out[-2].startswith("PASS: rs --help takes ")
    assert out[-1].startswith("PASS: rs check closed.rs takes ")
