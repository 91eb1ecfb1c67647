"""rs equal and rs minimize with .aut files, reachability, pictures and time limits."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from robotschemas.cli.main import main
from robotschemas.equivalence import METHODS, read_aut, write_aut
from robotschemas.equivalence._common import EQUIVALENCES, reachable
from robotschemas.semantics.lts import LTS, OK

PAPER = str(Path(__file__).resolve().parents[2] / "examples" / "paper.rs")


def run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def random_lts(n: int, seed: int) -> LTS:
    rng = np.random.default_rng(seed)
    src = np.repeat(np.arange(n, dtype=np.int64), 2)
    return LTS(("a", "tau"), 0, np.zeros(n, dtype=np.int8), src,
               rng.integers(0, 2, src.shape[0]), rng.integers(0, n, src.shape[0]))


def test_minimize_reduces_to_the_reachable_part_by_default(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    lts = random_lts(3000, 4)
    seen = int(reachable(lts).sum())
    assert seen < lts.num_states  # the test needs unreachable states
    path = tmp_path / "r.aut"
    write_aut(lts, path)
    code, out, _ = run(capsys, "minimize", str(path), "--json")
    data = json.loads(out)
    assert code == 0 and data["states"] == seen and data["file_states"] == 3000
    assert data["reachable_only"] is True
    code, out, _ = run(capsys, "minimize", str(path), "--json", "--no-reach")
    whole = json.loads(out)
    assert whole["states"] == 3000 and whole["reachable_only"] is False
    assert whole["blocks"] >= data["blocks"]
    code, out, _ = run(capsys, "minimize", str(path))
    assert code == 0 and f"{seen} reachable (of 3000) states" in out


def test_minimize_refines_once(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                               monkeypatch: pytest.MonkeyPatch) -> None:
    calls: list[str] = []
    real = METHODS["strong"]["signature"]

    def counted(lts: LTS, **kw: bool) -> np.ndarray:
        calls.append("signature")
        return real(lts, **kw)

    monkeypatch.setitem(METHODS["strong"], "signature", counted)
    path = tmp_path / "r.aut"
    write_aut(random_lts(500, 1), path)
    code, _, _ = run(capsys, "minimize", str(path), "--method", "signature")
    assert code == 0 and calls == ["signature"]


def test_minimize_writes_the_quotient_as_aut_dot_and_svg(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    lts = LTS.from_edges(4, [(0, "a", 1), (0, "a", 2), (1, "b", 3), (2, "b", 3)],
                         status=[0, 0, 0, OK])
    src = tmp_path / "in.aut"
    write_aut(lts, src)
    out_aut, dot = tmp_path / "q.aut", tmp_path / "q.dot"
    code, out, _ = run(capsys, "minimize", str(src), "--aut", str(out_aut), "--dot", str(dot))
    assert code == 0 and f"wrote {dot} (dot)" in out
    small = read_aut(out_aut)
    assert small.num_states == 3
    text = dot.read_text()
    assert text.count(" -> ") == 1 + small.num_transitions + 1  # start, edges, ok loop
    svg = tmp_path / "q.svg"
    code, _, err = run(capsys, "minimize", str(src), "--svg", str(svg))
    if code == 0:
        assert svg.read_text().lstrip().startswith("<?xml")
    else:
        assert "graphviz" in err  # dot is not installed here


def test_minimize_never_writes_over_its_input(tmp_path: Path,
                                              capsys: pytest.CaptureFixture[str]) -> None:
    src = tmp_path / "in.aut"
    write_aut(LTS.from_edges(2, [(0, "a", 1)]), src)
    before = src.read_text()
    code, _, err = run(capsys, "minimize", str(src), "--aut", str(src))
    assert code == 2 and "which this command reads" in err and src.read_text() == before
    code, _, err = run(capsys, "minimize", str(src), "--aut", str(tmp_path / "no" / "x.aut"))
    assert code == 2 and "no such folder" in err


@pytest.mark.parametrize(("content", "where"), [
    (b"des (0, 1, 99999999999)\n(0,a,1)\n", ":1: error: the header announces 99999999999"),
    (b"des (0, 1, 300000000)\n(0,a,1)\n", ":1: error: the header announces 300000000"),
    (b'des (0, 1, 2)\n(0,"\xff",1)\n', ":2: error: not UTF-8"),
])
def test_bad_aut_files_get_located_errors(content: bytes, where: str, tmp_path: Path,
                                          capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "bad.aut"
    path.write_bytes(content)
    for argv in (["minimize", str(path)], ["equal", str(path), str(path)]):
        code, _, err = run(capsys, *argv)
        assert code == 2 and err.startswith(f"{path}{where}"), err
        assert "Traceback" not in err and err.count("\n") == 1


def test_minimize_random_bytes_in_a_subprocess(tmp_path: Path) -> None:
    path = tmp_path / "noise.aut"
    path.write_bytes(np.random.default_rng(9).bytes(2048))
    done = subprocess.run([sys.executable, "-m", "robotschemas.cli.main", "minimize",
                           str(path)], capture_output=True, text=True, timeout=60,
                          check=False)
    assert done.returncode == 2
    assert done.stderr.startswith(f"{path}:") and ": error: " in done.stderr
    assert "Traceback" not in done.stderr


def test_equal_two_aut_files_and_a_plan_with_an_aut(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    relay, a, b = (str(tmp_path / f) for f in ("relay.aut", "a.aut", "b.aut"))
    assert run(capsys, "lts", PAPER, "Relay15", "--aut", relay)[0] == 0
    assert run(capsys, "lts", PAPER, "-e", "INF # NULL", "--aut", a)[0] == 0
    assert run(capsys, "lts", PAPER, "-e", "INF ## NULL ## INF", "--aut", b)[0] == 0
    code, out, _ = run(capsys, "equal", PAPER, "Relay15", relay)
    assert code == 0 and out == f"Relay15 and {relay} are strongly bisimilar (18 and 18 states)\n"
    code, out, _ = run(capsys, "equal", a, b, "--json")
    data = json.loads(out)
    assert code == 1 and data["witness"] == ["ok"] and data["formula"] == "ok"
    # the witness for the files is the one for the plans they were written from
    code, plans, _ = run(capsys, "equal", PAPER, "-e", "INF # NULL", "-e", "INF ## NULL ## INF",
                         "--json")
    assert code == 1 and {k: v for k, v in json.loads(plans).items()} == data
    code, out, _ = run(capsys, "equal", PAPER, b, "-e", "INF # NULL")
    assert code == 1 and "holds for INF # NULL only; replayed on both" in out


def test_equal_operand_misuse(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    a = str(tmp_path / "a.aut")
    write_aut(LTS.from_edges(1, []), a)
    code, _, err = run(capsys, "equal", a, "Relay15")
    assert code == 2 and "give the plan first" in err
    code, _, err = run(capsys, "equal", a)
    assert code == 2 and "exactly two" in err
    code, _, err = run(capsys, "equal", PAPER, a, "-e", "NULL", "--algebraic")
    assert code == 2 and "--algebraic" in err


def test_undecided_answers_exit_3(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, "equal", PAPER, "-e", "DELAY[1] :: RAN", "-e", "RAN",
                       "--max-states", "50")
    assert code == 3 and out.startswith("not decided: ")
    code, out, _ = run(capsys, "equal", PAPER, "-e", "A ; B", "-e", "B ; A",
                       "--algebraic")
    assert code == 3 and "not decided by the algebra" in out
    code, out, _ = run(capsys, "equal", PAPER, "-e", "A ; NULL", "-e", "A", "--algebraic",
                       "--json")
    assert code == 3 and json.loads(out)["equal"] is None


def test_timeouts(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "r.aut"
    write_aut(random_lts(200_000, 3), path)
    out_aut = tmp_path / "q.aut"
    code, _, err = run(capsys, "minimize", str(path), "--timeout", "0.001", "--aut",
                       str(out_aut))
    assert code == 3 and "not finished within --timeout 0.001 s" in err
    assert not out_aut.exists()
    code, out, _ = run(capsys, "equal", str(path), str(path), "--timeout", "0.001")
    assert code == 3 and out.startswith("not decided: no answer within --timeout 0.001 s")
    code, out, _ = run(capsys, "equal", PAPER, "Ran4_lhs", "Ran4_rhs", "--timeout", "60")
    assert code == 0


def test_the_help_lists_every_method_and_equivalence() -> None:
    from robotschemas.cli import equivalence_cmds

    assert equivalence_cmds.EQUIVALENCES == EQUIVALENCES
    listed = "; ".join(f"{e}: {', '.join(table)}" for e, table in METHODS.items())
    assert listed == equivalence_cmds.METHOD_NAMES
