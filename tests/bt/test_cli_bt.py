"""``rs bt import`` and every program command on a ``.xml`` tree (docs/bt.md)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest

from robotschemas.cli.main import main

from .helpers import wrap

TREE = wrap("<Fallback>\n  <IsDocked/>\n  <RetryUntilSuccessful num_attempts='2'>"
            "<Dock speed='0.5'/></RetryUntilSuccessful>\n</Fallback>", "Main")

LEAVES = '''
from robotschemas.bt.runtime import leaf, get_input
from robotschemas.kernel import Abort

@leaf("IsDocked")
async def is_docked(ctx, **ports):
    raise Abort("not docked")

@leaf("Dock")
async def dock(ctx, **ports):
    assert get_input(ctx, "speed") == 0.5
    await ctx.sleep(2)
'''


@pytest.fixture
def tree(tmp_path: Path) -> Path:
    p = tmp_path / "tree.xml"
    p.write_text(TREE)
    return p


def test_import_writes_rs_that_check_accepts(tree: Path, tmp_path: Path,
                                             capsys: Any) -> None:
    assert main(["bt", "import", str(tree)]) == 0
    text = capsys.readouterr().out
    assert "Main = [Main_L3_Fallback]" in text
    out = tmp_path / "tree.rs"
    assert main(["bt", "import", str(tree), "-o", str(out)]) == 0
    assert capsys.readouterr().err == f"wrote {out}\n"
    assert main(["check", str(out)]) == 0
    assert main(["check", str(tree)]) == 0
    assert "ok (" in capsys.readouterr().out


def test_every_command_takes_a_tree(tree: Path, tmp_path: Path, capsys: Any) -> None:
    assert main(["analyze", str(tree), "Main", "--json"]) == 0
    a = json.loads(capsys.readouterr().out)
    assert (a["can_succeed"], a["can_abort"]) == (True, True)
    assert main(["lts", str(tree), "Main", "--json", "--leaf-model", "action=instant"]) == 0
    assert json.loads(capsys.readouterr().out)["complete"] is True
    assert main(["equal", str(tree), "Main", "-e", "Main", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["equal"] is True
    assert main(["minimize", str(tree), "Main", "--json"]) == 0
    capsys.readouterr()
    assert main(["defs", str(tree), "--json"]) == 0
    assert "Main" in [r["name"] for r in json.loads(capsys.readouterr().out)]
    leaves = tmp_path / "leaves.py"
    leaves.write_text(LEAVES)
    trace = tmp_path / "run.json"
    assert main(["run", str(tree), "Main", "--schemas", str(leaves), "--trace",
                 str(trace), "--json"]) == 0
    r = json.loads(capsys.readouterr().out)
    assert (r["status"], r["time"]) == ("ok", 2.0)
    assert main(["conform", str(tree), "Main", str(trace)]) == 0
    assert "conforms" in capsys.readouterr().out


def test_fmt_refuses_a_tree(tree: Path, capsys: Any) -> None:
    assert main(["fmt", str(tree)]) == 2
    assert "rs fmt formats RS text" in capsys.readouterr().err


def test_errors_are_located_in_the_xml(tmp_path: Path, capsys: Any) -> None:
    bad = tmp_path / "bad.xml"
    bad.write_text('<root BTCPP_format="4">\n<BehaviorTree ID="T">\n'
                   "  <Sequence><Frob><A/></Frob></Sequence>\n</BehaviorTree></root>")
    assert main(["analyze", str(bad), "T"]) == 2
    err = capsys.readouterr().err
    assert err.splitlines() == [
        f"{bad}:3:13: error: unknown control node <Frob> (it has children): give it in "
        "a control library with --controls FILE.rs",
        "      <Sequence><Frob><A/></Frob></Sequence>",
        "                ^~~~~"]


def test_an_error_in_the_models_file_quotes_the_models_file(tree: Path, tmp_path: Path,
                                                            capsys: Any) -> None:
    models = tmp_path / "m.xml"
    models.write_text("<root>\n<TreeNodesModel>\n<Widget ID='X'/>\n</TreeNodesModel></root>")
    assert main(["check", str(tree), "--models", str(models)]) == 2
    err = capsys.readouterr().err.splitlines()
    assert err[0].startswith(f"{models}:3:1: error: unknown element <Widget>")
    assert err[1] == "    <Widget ID='X'/>"


def test_a_real_subprocess(tree: Path) -> None:
    out = subprocess.run([sys.executable, "-m", "robotschemas.cli.main", "analyze",
                          str(tree), "Main"], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert "can succeed:    yes" in out.stdout
