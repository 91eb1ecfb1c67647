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


def test_the_kernel_facade_exports_what_it_lists() -> None:
    test_all_names_exist_once("robotschemas.kernel")


def test_every_error_the_tool_raises_on_purpose_derives_from_the_root() -> None:
    # arguments of the API checked at the boundary are RSError too (and ValueError or
    # TypeError, as callers expect)
    from robotschemas import RSError
    from robotschemas.equivalence import compare, minimize
    from robotschemas.equivalence.formula import FormulaSyntaxError
    from robotschemas.semantics.lts import LTS

    lts = LTS.from_edges(1, [])
    for bad in (lambda: compare(lts, lts, "weird"), lambda: minimize(object(), "strong")):
        with pytest.raises(RSError):
            bad()  # type: ignore[no-untyped-call]
    assert issubclass(FormulaSyntaxError, RSError) and issubclass(FormulaSyntaxError,
                                                                   ValueError)
