"""The behaviour-tree benchmark (``python -m bench --only bt``) runs: a smoke test."""

from __future__ import annotations

from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def test_the_benchmark_measures_a_generated_tree(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.syspath_prepend(str(ROOT))
    import bench.bench_bt as bench

    xml = bench.generate(40)
    assert xml == bench.generate(40)  # the same for the same seed
    m = bench.measure(xml, "Big", {}, 1)
    assert m["nodes"] >= 40
    assert m["states"] > 0 and m["transitions"] > 0
    assert min(m["import"], m["check"], m["explore"]) >= 0
