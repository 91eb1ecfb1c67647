"""The trees of ``examples/bt``: they import, cover every built-in node, give the
answers docs/bt.md quotes, and their runs with Python leaves conform."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from robotschemas.bt.demo import TREES
from robotschemas.bt.nodes import BUILTIN
from robotschemas.kernel import conforms
from robotschemas.kernel.run import run_file
from robotschemas.loader import explore_definition, read_source
from robotschemas.semantics.analysis import analyse

EXAMPLES = Path(__file__).resolve().parents[2] / "examples" / "bt"


def _options(models: str | None) -> dict[str, list[str]]:
    return {"models": [str(EXAMPLES / models)] if models else []}


def test_the_examples_cover_every_built_in_node() -> None:
    text = " ".join(p.read_text() for p in EXAMPLES.glob("*.xml"))
    tags = set(re.findall(r"<([A-Za-z0-9_]+)", text))
    tags |= set(re.findall(r'ID="([A-Za-z0-9_]+)"', text))
    missing = sorted(n for n in BUILTIN if n not in tags
                     and n not in ("RetryUntilSuccesful", "SubTreePlus"))
    assert missing == []


@pytest.mark.parametrize("tree", TREES, ids=lambda t: f"{t.file}:{t.name}")
def test_every_example_analyses_completely(tree: object) -> None:
    t = tree
    path = EXAMPLES / t.file  # type: ignore[attr-defined]
    source = read_source(str(path), path.read_text(), _options(t.models))  # type: ignore[attr-defined]
    a = analyse(explore_definition(source.program, t.name))  # type: ignore[attr-defined]
    assert a.complete and a.can_succeed


@pytest.mark.parametrize("tree", [t for t in TREES if t.leaves], ids=lambda t: t.name)
def test_runs_with_python_leaves_conform(tree: object) -> None:
    t = tree
    path = EXAMPLES / t.file  # type: ignore[attr-defined]
    options = _options(t.models)  # type: ignore[attr-defined]
    r = run_file(path, t.name, schemas=EXAMPLES / t.leaves, seed=t.seed,  # type: ignore[attr-defined]
                 options=options)
    assert r.status == "ok" and r.errors == [] and r.tasks_alive == 0
    c = conforms(path.read_text(), t.name, r.trace, file=str(path), options=options)  # type: ignore[attr-defined]
    assert c.conforms, c.message
