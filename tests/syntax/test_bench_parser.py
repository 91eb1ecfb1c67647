"""The parser benchmark (``python -m bench --only parser``) runs and its file is valid."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from robotschemas.syntax.check import check_program
from robotschemas.syntax.parser import parse_program

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture
def bench(monkeypatch: pytest.MonkeyPatch) -> object:
    monkeypatch.syspath_prepend(str(ROOT))
    import bench.bench_parser as module

    return module


def test_the_generated_file_is_clean_and_varied(bench: object) -> None:
    text = bench.generate(240)  # type: ignore[attr-defined]
    prog = parse_program(text, "bench.rs")
    assert check_program(prog).ok
    for construct in ("connect {", "expose {", "::", ":;", "##", " # ", "==", "//", "as g"):
        assert construct in text, construct
    assert any(line.startswith("    ; ") for line in text.splitlines())  # continuation


def test_main_prints_the_figures(bench: object, capsys: pytest.CaptureFixture[str]) -> None:
    code = bench.main(["--defs", "60", "--repeat", "1", "--target", "1",  # type: ignore
                       "--chain", "50,200"])
    out = capsys.readouterr().out
    assert code == 0
    assert "lines/s" in out and "tracemalloc" in out
    assert "       200 definitions  parse + check" in out
    assert "parsing and checking are linear: the time per definition" in out
    assert out.rstrip().splitlines()[-1].startswith("PASS: parse ")


def test_the_chained_file_uses_each_definition_in_the_next(bench: object) -> None:
    text = bench.chained(4)  # type: ignore[attr-defined]
    assert text == "port a, b\nschema A(a)(b)\nT0 = A\nT1 = T0 ; A\nT2 = T1 ; A\nT3 = T2 ; A\n"
    assert check_program(parse_program(text)).ok


def test_python_dash_m_bench_selects_one() -> None:
    res = subprocess.run([sys.executable, "-m", "bench", "--list"], cwd=ROOT,
                         capture_output=True, text=True, timeout=60, check=False)
    assert res.returncode == 0 and "parser" in res.stdout.split()
    res = subprocess.run([sys.executable, "-m", "bench", "--only", "nope"], cwd=ROOT,
                         capture_output=True, text=True, timeout=60, check=False)
    assert res.returncode == 2 and "no benchmark named nope" in res.stderr
