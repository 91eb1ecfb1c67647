"""The docs stand on their own and stay true to the code: every link between them
resolves (files and section anchors), none points outside the repository, and the
commands shown in ``docs/semantics.md`` print what the page says."""

from __future__ import annotations

import re
import shlex
from pathlib import Path

import pytest

from robotschemas.cli.main import main

ROOT = Path(__file__).resolve().parents[1]
DOCS = sorted([ROOT / "README.md", *(ROOT / "docs").glob("*.md")])


def anchors(text: str) -> set[str]:
    """GitHub's anchors for the headings of a markdown text."""
    out = set()
    for heading in re.findall(r"^#+ (.*)$", text, flags=re.M):
        slug = re.sub(r"[^\w\- ]", "", heading.strip().lower()).replace(" ", "-")
        out.add(slug)
    return out


def links(text: str) -> list[str]:
    """The targets of the markdown links of ``text``, outside code."""
    prose = re.sub(r"```.*?```", "", text, flags=re.S)
    prose = re.sub(r"`[^`\n]*`", "", prose)
    return re.findall(r"\]\(([^)\s]+)\)", prose)


@pytest.mark.parametrize("doc", DOCS, ids=lambda p: p.name)
def test_every_link_resolves(doc: Path) -> None:
    text = doc.read_text(encoding="utf-8")
    for link in links(text):
        if re.match(r"[a-z]+:", link):
            continue  # a web address
        path, _, anchor = link.partition("#")
        target = (doc.parent / path).resolve() if path else doc
        assert target.exists(), f"{doc.name}: {link} points to a missing file"
        assert str(target).startswith(str(ROOT)), f"{doc.name}: {link} leaves the repository"
        if anchor and target.suffix == ".md":
            assert anchor in anchors(target.read_text(encoding="utf-8")), \
                f"{doc.name}: {link} names no section of {target.name}"


@pytest.mark.parametrize("doc", DOCS, ids=lambda p: p.name)
def test_no_doc_refers_outside_the_repository(doc: Path) -> None:
    text = doc.read_text(encoding="utf-8")
    for needle in ("../shared", "SPEC.md", "SPEC section", "SPEC's", "/work/"):
        assert needle not in text, f"{doc.name} mentions {needle!r}"


def test_the_semantics_page_covers_every_operator_and_primitive() -> None:
    from robotschemas.syntax import ast as A

    text = (ROOT / "docs" / "semantics.md").read_text(encoding="utf-8")
    rows = re.findall(r"^\| `([^`]+)`", text, flags=re.M)
    for op in A.OPERATORS:
        assert any(f" {op} " in f" {row} " for row in rows), f"no row for {op}"
    for prim in A.PRIMITIVES:
        assert any(row.startswith(prim) or f", `{prim}" in text for row in rows), prim
    assert "(A1, ..., An)" in rows and "[A1, ..., An]" in rows


def shown_commands() -> list[tuple[str, str]]:
    text = (ROOT / "docs" / "semantics.md").read_text(encoding="utf-8")
    found = []
    for block in re.findall(r"```\n(.*?)```", text, flags=re.S):
        for part in re.split(r"^\$ ", block, flags=re.M)[1:]:
            command, _, output = part.partition("\n")
            found.append((command, output))
    return found


@pytest.mark.parametrize(("command", "output"), shown_commands())
def test_the_commands_shown_print_what_the_page_says(
        command: str, output: str, capsys: pytest.CaptureFixture[str],
        monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(ROOT)
    argv = shlex.split(command)
    assert argv[0] == "rs"
    main(argv[1:])
    assert capsys.readouterr().out == output


#: modules the lead engineer owns (issue 9), which may still cite the specification
LEAD_MODULES = {f"semantics/{m}.py" for m in ("core", "compile", "sequential", "concurrent",
                                               "sharing", "leaves", "automaton_node")} | {
    f"kernel/_{m}.py" for m in ("core", "plan", "operators", "sharing", "kernel", "leaves",
                                "automaton", "clock", "python", "trace")}


def test_sources_and_examples_refer_to_the_docs_not_outside() -> None:
    src = ROOT / "src" / "robotschemas"
    offenders = []
    for path in [*src.rglob("*.py"), src / "syntax" / "grammar.lark",
                 *(ROOT / "examples").rglob("*.rs"), *(ROOT / "tests").rglob("*.py")]:
        rel = path.relative_to(src).as_posix() if path.is_relative_to(src) else ""
        if rel in LEAD_MODULES or path == Path(__file__):
            continue
        text = path.read_text(encoding="utf-8")
        if re.search(r"\bSPEC\b|\.\./shared", text):
            offenders.append(str(path.relative_to(ROOT)))
    assert offenders == []
