"""``rs verify``: output, JSON, exit codes, formula errors; the counterexample file as
``rs conform`` and ``rs run --replay`` read it; ``--svg``."""

from __future__ import annotations

import json
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from robotschemas.cli.main import main

Capture = pytest.CaptureFixture[str]

PLAN = """port grasp: 0..1, release: 0..1
Gripper = IN[grasp]<x> : OUT[release, x]
Hold = IN[grasp]<x> : (DELAY[2] ; OUT[release, x])
Plain = NULL
property Ends = Gripper |= always (grasp?_ -> eventually @end)
property Quick = Hold |= always (grasp?_ -> eventually[<=1] @end)
property Live = Gripper |=mu [true*]<true>true
"""


@pytest.fixture
def here(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    monkeypatch.chdir(tmp_path)
    (tmp_path / "g.rs").write_text(PLAN, encoding="utf-8")
    return tmp_path


def untime(text: str) -> str:
    return re.sub(r"; \d+\.\d\d s\)", "; T s)", text)


def test_every_declared_property(here: Path, capsys: Capture) -> None:
    assert main(["verify", "g.rs"]) == 1
    out = capsys.readouterr()
    assert out.err == ""
    assert untime(out.out) == (
        "Ends (Gripper |= always (grasp?_ -> eventually @end)): holds (32 product states; "
        "liveness: nested depth-first search of the product; T s)\n"
        "Quick (Hold |= always (grasp?_ -> eventually[<=1] @end)): FAILS (28 product "
        "states; safety: breadth-first search of the product; T s)\n"
        "  counterexample: a run of 4 steps after which the property cannot hold any "
        "more, whatever comes next\n"
        "      1  t=0   grasp?0  the environment writes grasp\n"
        "      2  t=0   tau      IN[grasp]\n"
        "      3  t=0   tick     DELAY[2 left]\n"
        "      4  t=1   tick     DELAY[1 left]\n"
        "    the run is then running\n"
        "Live (Gripper |=mu [true*]<true>true): holds (18 states; mu-calculus: global "
        "fixpoints on the minimised LTS; T s)\n")


def test_properties_of_one_plan_and_formulas_on_the_command_line(here: Path,
                                                                 capsys: Capture) -> None:
    assert main(["verify", "g.rs", "Gripper"]) == 0
    assert [ln.split(" (")[0] for ln in capsys.readouterr().out.splitlines()] == [
        "Ends", "Live"]
    assert main(["verify", "g.rs", "Hold", "-p", "eventually[<=2] @end", "--mu",
                 "<true*.ok>true", "--untimed"]) == 0
    out = untime(capsys.readouterr().out)
    assert out.startswith("Hold |= eventually[<=2] @end: holds (")
    assert "Hold |=mu <true*.ok>true: holds (" in out


def test_json_is_exactly_the_documented_shape(here: Path, capsys: Capture) -> None:
    assert main(["verify", "g.rs", "--json"]) == 1
    data = json.loads(capsys.readouterr().out)
    assert list(data) == ["results"]
    assert [list(r) for r in data["results"]] == [
        ["property", "holds", "complete", "states", "counterexample"]] * 3
    ends, quick, live = data["results"]
    assert (ends["property"], ends["holds"], ends["counterexample"]) == ("Ends", True, None)
    assert quick["holds"] is False and quick["complete"] is True
    assert quick["counterexample"] == {"kind": "finite",
                                       "prefix": ["grasp?0", "tau", "tick", "tick"],
                                       "cycle": []}
    assert live == {"property": "Live", "holds": True, "complete": True, "states": 18,
                    "counterexample": None}


def test_lasso_counterexample_in_json(here: Path, capsys: Capture) -> None:
    assert main(["verify", "g.rs", "Gripper", "-p", "eventually @end", "--json"]) == 1
    (r,) = json.loads(capsys.readouterr().out)["results"]
    assert r["property"] == "Gripper |= eventually @end"
    assert r["counterexample"] == {"kind": "lasso", "prefix": [], "cycle": ["tick"]}


def test_exit_3_when_inconclusive(here: Path, capsys: Capture) -> None:
    (here / "grow.rs").write_text("port a, b\nGrow = IN[a]<v> :: OUT[b, v]\n")
    code = main(["verify", "grow.rs", "Grow", "-p", "never @abort", "--max-states", "40",
                 "--untimed"])
    out = capsys.readouterr().out
    assert code == 3
    assert "INCONCLUSIVE" in out and "the state bound (40 states) was reached" in out
    # a failure found in the part explored wins over an inconclusive verdict
    assert main(["verify", "grow.rs", "Grow", "-p", "never @abort", "-p", "never b!1",
                 "--max-states", "40", "--untimed"]) == 1


def test_a_formula_error_is_located_with_a_caret(here: Path, capsys: Capture) -> None:
    assert main(["verify", "g.rs", "Gripper", "-p", "always (grasp?_ -> & @end)"]) == 2
    assert capsys.readouterr().err == (
        "<formula>:1:20: error: unexpected character '&'\n"
        "    always (grasp?_ -> & @end)\n"
        "                       ^\n")
    assert main(["verify", "g.rs", "Gripper", "-p", "true", "-p", "eventualy @ok"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("<formula 2>:1:1: error: unexpected 'eventualy' (a label is")
    assert err.endswith("    eventualy @ok\n    ^~~~~~~~~\n")


def test_a_declared_formula_error_is_located_in_the_file(here: Path,
                                                         capsys: Capture) -> None:
    (here / "bad.rs").write_text("T = NULL\nproperty P = T |= always (@ok or)\n")
    assert main(["verify", "bad.rs"]) == 2
    assert capsys.readouterr().err == (
        "bad.rs:2:33: error: unexpected ')'; expected a formula\n"
        "    property P = T |= always (@ok or)\n"
        "                                    ^\n")


@pytest.mark.parametrize(("argv", "message"), [
    (["verify", "g.rs", "-p", "true"], "give the PLAN the formulas are about"),
    (["verify", "g.rs", "Nope", "-p", "true"], "'Nope' is not defined"),
    (["verify", "g.rs", "Plain"], "declares no property for Plain"),
    (["verify", "g.rs", "Gripper", "--mu", "mu X. [true*]X"], "not alternation-free"),
    (["verify", "g.rs", "Gripper", "-p", "always (grasp?x or not grasp?x)"], None),
])
def test_misuse_is_exit_2(here: Path, capsys: Capture, argv: list[str],
                          message: str | None) -> None:
    code = main(argv)
    err = capsys.readouterr().err
    if message is None:  # a variable used alone is bound there: any value
        assert code == 0 and err == ""
        return
    assert code == 2 and message in err and "Traceback" not in err


def test_counterexample_file_conforms_and_replays(here: Path, capsys: Capture) -> None:
    assert main(["verify", "g.rs", "Quick", "--counterexample", "c.json"]) == 2  # no plan
    capsys.readouterr()
    assert main(["verify", "g.rs", "Hold", "--counterexample", "c.json"]) == 1
    assert "wrote c.json" in capsys.readouterr().out
    data = json.loads((here / "c.json").read_text())
    assert (data["format"], data["version"], data["definition"]) == (
        "robotschemas-trace", 1, "Hold")
    cex = data["counterexample"]
    assert cex["property"] == "Quick" and cex["kind"] == "finite"
    assert cex["loop_start"] is None
    assert [(s["label"], s["t"]) for s in cex["steps"]] == [
        ("grasp?0", 0), ("tau", 0), ("tick", 0), ("tick", 1)]
    assert data["events"] == [
        {"kind": "input", "t": 0, "port": "grasp", "value": 0},
        {"kind": "stop", "t": 2, "status": "running", "reason": "counterexample"}]
    assert main(["conform", "g.rs", "Hold", "c.json"]) == 0
    assert "conforms" in capsys.readouterr().out
    assert main(["run", "g.rs", "Hold", "--replay", "c.json"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("Hold: ok at t=2 ")
    assert "outputs: release!0@2" in out
    assert "replay: the run shows the 3 observable steps of the counterexample" in out


def test_a_lasso_file_covers_one_pass_of_the_cycle(here: Path, capsys: Capture) -> None:
    (here / "echo.rs").write_text("port a, b\nEcho = IN[a]<v> :; OUT[b, v]\n")
    assert main(["verify", "echo.rs", "Echo", "-p", "always (a?_ -> eventually b!_)",
                 "--counterexample", "e.json"]) == 1
    capsys.readouterr()
    data = json.loads((here / "e.json").read_text())
    cex = data["counterexample"]
    assert cex["kind"] == "lasso" and cex["cycle"] == ["tick"]
    assert cex["loop_start"] == len(cex["prefix"])
    assert data["status"] == "running"
    kinds = [e["kind"] for e in data["events"]]
    assert kinds[-1] == "stop" and "input" in kinds
    assert main(["conform", "echo.rs", "Echo", "e.json"]) == 0
    # the kernel's environment reads every output at once, so its run takes another
    # of the plan's behaviours; the replay says where it departs
    main(["run", "echo.rs", "Echo", "--replay", "e.json"])
    assert "replay: the run departs from the counterexample at" in capsys.readouterr().out


def test_svg(here: Path, capsys: Capture) -> None:
    if shutil.which("dot") is None:
        pytest.skip("graphviz's dot is not installed")
    assert main(["verify", "g.rs", "Hold", "--svg", "c.svg"]) == 1
    svg = (here / "c.svg").read_text()
    assert svg.lstrip().startswith("<?xml") and "Quick: counterexample" in svg
    assert "DELAY[2 left]" in svg


def test_no_counterexample_to_write(here: Path, capsys: Capture) -> None:
    assert main(["verify", "g.rs", "Gripper", "--counterexample", "c.json"]) == 0
    assert "no LTL property failed: no counterexample to write" in capsys.readouterr().out
    assert not (here / "c.json").exists()


def test_a_real_subprocess(here: Path) -> None:
    proc = subprocess.run([sys.executable, "-m", "robotschemas.cli.main", "verify", "g.rs",
                           "Gripper", "-p", "never @abort", "--json"], capture_output=True,
                          text=True, timeout=120, check=False)
    assert proc.returncode == 0, proc.stderr
    assert json.loads(proc.stdout)["results"][0]["holds"] is True


def test_a_behaviour_tree_file(capsys: Capture) -> None:
    # a .xml file goes through its front end, as for rs analyze
    tree = str(Path(__file__).resolve().parents[2] / "examples" / "bt" / "fetch.xml")
    assert main(["verify", tree, "Fetch", "-p", "never @abort", "--json"]) == 1
    (r,) = json.loads(capsys.readouterr().out)["results"]
    assert r["holds"] is False and r["counterexample"]["kind"] == "finite"
