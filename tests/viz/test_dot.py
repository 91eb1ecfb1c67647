"""LTS pictures (viz/dot.py): --hide-tau and the note on large pictures."""

from __future__ import annotations

from pathlib import Path

import pytest

from robotschemas.cli.main import main
from robotschemas.equivalence import compare
from robotschemas.loader import explore_definition
from robotschemas.syntax.parser import parse_program
from robotschemas.viz.dot import LARGE_PICTURE, large_picture_note, without_tau

CLOSED = Path(__file__).resolve().parents[2] / "examples" / "closed.rs"


def test_hide_tau_draws_the_branching_minimised_lts(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    full, small = tmp_path / "full.dot", tmp_path / "small.dot"
    assert main(["lts", str(CLOSED), "Ring3", "--dot", str(full)]) == 0
    err = capsys.readouterr().err
    assert "rs: note: the picture has 69 states" in err and "--hide-tau draws" in err
    assert main(["lts", str(CLOSED), "Ring3", "--dot", str(small), "--hide-tau"]) == 0
    assert capsys.readouterr().err == ""
    lts = explore_definition(parse_program(CLOSED.read_text(), str(CLOSED)), "Ring3").lts
    drawn = without_tau(lts)
    assert drawn.num_states < LARGE_PICTURE < lts.num_states
    assert compare(drawn, lts, "branching").equal
    assert small.read_text().count(" -> ") == 1 + drawn.num_transitions + int(
        (drawn.status != 0).sum())


def test_small_pictures_get_no_note() -> None:
    lts = explore_definition(parse_program(CLOSED.read_text(), str(CLOSED)), "Relay15").lts
    assert large_picture_note(lts) is None
