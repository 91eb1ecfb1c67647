"""The verify benchmark (``python -m bench --only verify``) runs and prints its table."""

from __future__ import annotations

from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture
def bench(monkeypatch: pytest.MonkeyPatch) -> object:
    monkeypatch.syspath_prepend(str(ROOT))
    import bench.bench_verify as module

    return module


def test_main_runs_without_spin(bench: object, capsys: pytest.CaptureFixture[str]) -> None:
    code = bench.main(["--families", "loops", "--sizes", "1", "--repeat", "1",  # type: ignore
                       "--no-spin"])
    out = capsys.readouterr().out
    assert code == 0
    assert "loops: N concurrent IN:OUT loops (untimed)" in out
    rows = [ln.split() for ln in out.splitlines() if ln.strip().startswith("1 ")]
    assert [(r[1], r[2]) for r in rows] == [("response", "True"), ("safety", "True")]
    assert "no verdict" in out


def test_the_properties_hold_in_the_plans(bench: object) -> None:
    from robotschemas.verify import Property, verify

    for family in ("pipeline", "loops", "alarm"):
        text = bench.plan_text(family, 1)  # type: ignore[attr-defined]
        props = bench.properties(family, 1)  # type: ignore[attr-defined]
        timed = family == "alarm"
        verdicts = verify(text, "Plan", [Property(k, "Plan", f) for k, f in props.items()],
                          timed=timed).verdicts
        assert [v.holds for v in verdicts] == [True, True], family
