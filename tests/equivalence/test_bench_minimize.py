"""The minimisation benchmark's whole-process part runs (on small files)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture
def mp(monkeypatch: pytest.MonkeyPatch) -> Any:
    monkeypatch.syspath_prepend(str(ROOT))
    import bench._minimize_process as module

    return module


def test_files_readers_and_the_process_figures(mp: Any, tmp_path: Path) -> None:
    small = mp.file_2m(tmp_path, 2000)
    fast, lines = mp.read_figures(small, 1)
    assert fast["transitions"] == lines["transitions"] > 5000
    assert fast["seconds"] > 0 and lines["peak_mb"] > 0
    got = mp.process(["minimize", str(small), "--json"], 1)
    assert got["output"]["transitions"] == fast["transitions"]
    assert got["output"]["reachable_only"] is True and got["peak_mb"] > 0
    again = mp.process(["minimize", str(small), "--equiv", "branching", "--json"], 1)
    assert again["output"]["blocks"] <= got["output"]["blocks"]
