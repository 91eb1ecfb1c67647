"""Helpers shared by the kernel tests."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

from robotschemas.kernel import RunResult, conforms, run

#: automata used across the tests (so plans need no Python)
AUTOMATA = """\
port a, b: 0..9, x, y, p, q
automaton A { initial s0  ok s1  s0 -> s1 : tick }
automaton B { initial s0  ok s1  s0 -> s1 : tick }
automaton Light { initial on  on -> on : tick }
automaton Blink()(q) { initial s0  s0 -> s1 : tick  s1 -> s0 : q!1 }
automaton Echo(a)(q) { initial s0  ok s2  s0 -> s1[v] : a?v  s1[v] -> s2 : q!v }
automaton Count[n] <r> { initial s[0]  ok done
    s[i] -> t[i + 1] when i < n : tick
    t[i] -> s[i] : r := i
    s[i] -> done when i >= n : tau }
automaton Set[n] <r> { initial s0  ok s1  s0 -> s1 : r := n }
automaton Gate(a)() { initial s0  ok s1  abort s2  s0 -> s1 : a?1  s0 -> s2 : a?0 }
"""


def go(term: str, src: str = AUTOMATA, **options: Any) -> RunResult:
    """Run ``term`` in the context of ``src`` (default: :data:`AUTOMATA`)."""
    return run(src, term=term, **options)


def events(r: RunResult, *kinds: str) -> list[dict[str, Any]]:
    return r.trace.of_kind(*kinds) if kinds else r.trace.events()


def created(r: RunResult, name: str) -> list[dict[str, Any]]:
    return [e for e in r.trace.of_kind("create") if e["name"] == name]


def ended(r: RunResult, pid: int) -> dict[str, Any]:
    (e,) = [e for e in r.trace.of_kind("end") if e["id"] == pid]
    return e


def start_end(r: RunResult, name: str) -> list[tuple[float, float, str, str]]:
    """(created, ended, status, cause) of every instance named ``name``."""
    out = []
    for c in created(r, name):
        e = ended(r, c["id"])
        out.append((c["t"], e["t"], e["status"], e["cause"]))
    return out


def assert_conforms(r: RunResult, src: str = AUTOMATA, term: str | None = None,
                    name: str | None = None) -> None:
    c = conforms(src, name, r.trace, term=term or (None if name else r.trace.header["term"]))
    assert c.conforms, c.message


def assert_each_instance_ends_once(r: RunResult) -> None:
    ids = [e["id"] for e in r.trace.of_kind("create")]
    ends = [e["id"] for e in r.trace.of_kind("end")]
    assert sorted(ids) == sorted(ends), "some instance did not end exactly once"


def plan_folder(folder: Path, monkeypatch: pytest.MonkeyPatch, plan: str,
                schemas: str) -> Path:
    """``folder`` as the working folder, holding ``p.rs`` (``plan``) and ``p.py``
    (``schemas``), for tests of the command line."""
    monkeypatch.chdir(folder)
    (folder / "p.rs").write_text(plan)
    (folder / "p.py").write_text(schemas)
    return folder
