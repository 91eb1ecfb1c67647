"""Fixtures of the command-line tests."""

from __future__ import annotations

from pathlib import Path

import pytest


@pytest.fixture
def here(tmp_path: Path, monkeypatch: pytest.MonkeyPatch, request: pytest.FixtureRequest
         ) -> Path:
    """A fresh working folder holding ``p.rs``, the test module's ``PLAN``."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / "p.rs").write_text(request.module.PLAN, encoding="utf-8")
    return tmp_path
