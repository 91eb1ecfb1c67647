"""Reading inputs and writing outputs on the command line (``robotschemas.cli.files``):
BOM, non-UTF-8 text located, outputs that would overwrite an input, symbolic links,
missing folders, through ``rs ...`` as a user types it."""

from __future__ import annotations

import json
import os
from pathlib import Path

import pytest

from robotschemas.cli.files import FileError, Outputs, decode_text
from robotschemas.cli.main import main

Capture = pytest.CaptureFixture[str]
PLAN = "port a, b\nRelay = IN[a]<v> : OUT[b, v]\n"


# ------------------------------------------------------------------------ inputs

def test_a_byte_order_mark_is_accepted(here: Path, capsys: Capture) -> None:
    (here / "bom.rs").write_bytes(b"\xef\xbb\xbfschema A\nT = A ; Foo\n")
    assert main(["check", "bom.rs"]) == 2
    # columns of line 1 and 2 are those of the text without the mark
    assert capsys.readouterr().err == ("bom.rs:2:9: error: undefined schema or definition "
                                       "'Foo'\n    T = A ; Foo\n            ^~~\n")
    (here / "ok.rs").write_bytes(b"\xef\xbb\xbfschema A\nT = A\n")
    assert main(["check", "ok.rs"]) == 0
    assert capsys.readouterr().out == "ok.rs: ok (1 definition)\n"


def test_non_utf8_text_is_located_at_its_first_bad_byte(here: Path, capsys: Capture) -> None:
    (here / "bad.rs").write_bytes(b"schema A\nT = A ; \xc3\xa9B \xe9 A\n\xff\n")
    assert main(["check", "bad.rs"]) == 2
    # line 2, column 12: the columns count characters ('\xc3\xa9' is one: é)
    assert capsys.readouterr().err == (
        "bad.rs:2:12: error: not UTF-8 text (invalid continuation byte 0xe9)\n"
        "    T = A ; \u00e9B \ufffd A\n"
        "               ^\n")


def test_decode_text_reports_a_truncated_character() -> None:
    with pytest.raises(FileError) as info:
        decode_text(b"T = A\nU = \xe2\x82", "t.rs")
    assert info.value.message.splitlines()[0] == (
        "t.rs:2:5: error: not UTF-8 text (unexpected end of data 0xe2 0x82)")


# ----------------------------------------------------------------------- outputs

def test_an_output_never_overwrites_the_program(here: Path, capsys: Capture) -> None:
    assert main(["lts", "p.rs", "-e", "NULL", "--aut", "p.rs"]) == 2
    assert capsys.readouterr().err == ("rs: error: --aut p.rs: that is p.rs, which this "
                                       "command reads; choose another file\n")
    assert (here / "p.rs").read_text(encoding="utf-8") == PLAN


def test_an_output_through_a_link_to_the_program_is_refused(here: Path,
                                                            capsys: Capture) -> None:
    os.symlink(here / "p.rs", here / "link.aut")
    assert main(["lts", "p.rs", "Relay", "--aut", "link.aut"]) == 2
    assert "--aut link.aut: that is p.rs, which this command reads" in capsys.readouterr().err
    assert (here / "p.rs").read_text(encoding="utf-8") == PLAN


def test_a_link_is_replaced_not_followed(here: Path, capsys: Capture) -> None:
    (here / "precious.json").write_text("keep me", encoding="utf-8")
    os.symlink(here / "precious.json", here / "t.json")
    assert main(["run", "p.rs", "Relay", "--input", "a=1@1", "--trace", "t.json"]) == 0
    assert (here / "precious.json").read_text(encoding="utf-8") == "keep me"
    assert not (here / "t.json").is_symlink()
    assert json.loads((here / "t.json").read_text(encoding="utf-8"))["status"] == "ok"
    assert "wrote trace t.json" in capsys.readouterr().out


def test_a_missing_folder_is_a_clean_error_before_any_work(here: Path,
                                                           capsys: Capture) -> None:
    assert main(["lts", "p.rs", "Relay", "--aut", "/nonexistent/x.aut"]) == 2
    assert capsys.readouterr() == ("", "rs: error: --aut /nonexistent/x.aut: no such folder "
                                   "/nonexistent\n")
    assert main(["run", "p.rs", "Relay", "--timeline", "no/such/t.svg"]) == 2
    assert capsys.readouterr().err == ("rs: error: --timeline no/such/t.svg: no such folder "
                                       "no/such\n")
    assert main(["minimize", "p.rs", "Relay", "--aut", "gone/m.aut"]) == 2
    assert capsys.readouterr().err == "rs: error: --aut gone/m.aut: no such folder gone\n"


def test_two_options_naming_one_file_and_a_folder_are_refused(here: Path,
                                                               capsys: Capture) -> None:
    assert main(["lts", "p.rs", "Relay", "--dot", "x", "--svg", "./x"]) == 2
    assert capsys.readouterr().err == "rs: error: --dot and --svg name the same file ./x\n"
    (here / "d").mkdir()
    assert main(["lts", "p.rs", "Relay", "--aut", "d"]) == 2
    assert capsys.readouterr().err == "rs: error: --aut d: it is a folder\n"


def test_a_schema_file_is_an_input_too(here: Path, capsys: Capture) -> None:
    (here / "s.py").write_text("", encoding="utf-8")
    assert main(["run", "p.rs", "Relay", "--schemas", "s.py", "--trace", "s.py"]) == 2
    assert "--trace s.py: that is s.py, which this command reads" in capsys.readouterr().err
    assert (here / "s.py").read_text(encoding="utf-8") == ""


def test_an_unwritable_file_is_one_line(here: Path) -> None:
    outputs = Outputs(["p.rs"], {"--aut": "out.aut"})

    def fail(path: str) -> None:
        raise PermissionError(13, "Permission denied", path)

    with pytest.raises(FileError) as info:
        outputs.write("--aut", fail)
    assert info.value.message == "rs: error: cannot write out.aut: Permission denied"


def test_bt_import_never_overwrites_its_tree(here: Path, capsys: Capture) -> None:
    tree = Path(__file__).resolve().parents[2] / "examples" / "bt" / "fetch.xml"
    (here / "t.xml").write_text(tree.read_text(encoding="utf-8"), encoding="utf-8")
    before = (here / "t.xml").read_text(encoding="utf-8")
    assert main(["bt", "import", "t.xml", "-o", "t.xml"]) == 2
    assert capsys.readouterr().err == ("rs: error: -o t.xml: that is t.xml, which this "
                                       "command reads; choose another file\n")
    assert (here / "t.xml").read_text(encoding="utf-8") == before
    assert main(["bt", "import", "t.xml", "-o", "t.rs"]) == 0
    assert (here / "t.rs").read_text(encoding="utf-8").startswith("//")


def test_rs_view_never_overwrites_its_trace(here: Path, capsys: Capture) -> None:
    assert main(["run", "p.rs", "Relay", "--input", "a=1@1", "--trace", "t.html"]) == 0
    before = (here / "t.html").read_bytes()
    capsys.readouterr()
    # the default page name is the trace's with .html: here the trace itself
    assert main(["view", "t.html"]) == 2
    assert capsys.readouterr().err == ("rs: error: -o t.html: that is t.html, which this "
                                       "command reads; choose another file\n")
    assert (here / "t.html").read_bytes() == before
    assert main(["view", "p.rs", "Relay", "--lts", "-o", "p.rs"]) == 2
    assert "-o p.rs: that is p.rs, which this command reads" in capsys.readouterr().err
    assert main(["view", "t.html", "--port", "70000", "--serve"]) == 2
    assert "argument --port: a port is 0 to 65535, got 70000" in capsys.readouterr().err
