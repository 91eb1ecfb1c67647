"""The public facades: every name in ``__all__`` exists and is exported exactly once."""

from __future__ import annotations

import importlib

import pytest

PACKAGES = ["robotschemas", "robotschemas.automata", "robotschemas.equivalence",
            "robotschemas.bt", "robotschemas.viz.web", "robotschemas.verify"]


@pytest.mark.parametrize("name", PACKAGES)
def test_all_names_exist_once(name: str) -> None:
    module = importlib.import_module(name)
    exported = list(module.__all__)
    assert len(exported) == len(set(exported)), "a name is listed twice in __all__"
    for item in exported:
        assert hasattr(module, item), f"{name}.{item} is listed but missing"


def test_the_top_level_facade_parses_and_checks() -> None:
    import robotschemas as rs

    program = rs.parse_program("schema A\nT = A ; A", "t.rs")
    assert rs.check_program(program).ok
    assert rs.format_term(rs.parse_term("(A ; A)")) == "A ; A"
