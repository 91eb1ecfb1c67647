"""Aldebaran .aut input and output: the vectorised reader against the line reader."""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np
import pytest
from equivalence_strategies import ltss, same_lts
from hypothesis import given, settings
from hypothesis import strategies as st

from robotschemas.equivalence import AutFormatError, _aut_fast, read_aut, write_aut
from robotschemas.equivalence._aut_lines import ISOLATED_LIMIT, read_aut_lines
from robotschemas.errors import RSError
from robotschemas.semantics.lts import ABORT, LTS, OK

pytestmark = pytest.mark.usefixtures("backend")

LABELS = ("a?1", "b!0", "c.1", "tau", "tick", "send(1,2)", "a rather long label 12345")


def both(text: str) -> tuple[LTS, LTS]:
    """The LTS read by the vectorised reader and by the line reader."""
    return read_aut(io.StringIO(text)), read_aut_lines(io.StringIO(text))


def same_exactly(x: LTS, y: LTS) -> bool:
    """Equal as data: labels in the same order, the same arrays."""
    return (
        x.labels == y.labels
        and x.initial == y.initial
        and np.array_equal(x.status, y.status)
        and np.array_equal(x.src, y.src)
        and np.array_equal(x.lab, y.lab)
        and np.array_equal(x.dst, y.dst)
    )


@settings(max_examples=80, deadline=None)
@given(ltss(labels=("a?1", "b!0", "c.1", "tau", "tick"), quiet_ends=True))
def test_round_trip(lts: LTS) -> None:
    buf = io.StringIO()
    write_aut(lts, buf)
    back = read_aut(io.StringIO(buf.getvalue()))
    assert same_lts(lts, back)


@st.composite
def aut_texts(draw: st.DrawFn) -> str:
    """A valid .aut text in the many spellings readers meet (and the fast path skips)."""
    lts = draw(ltss(max_states=8, max_transitions=30, labels=LABELS, quiet_ends=True))
    buf = io.StringIO()
    write_aut(lts, buf)
    head, *lines = buf.getvalue().splitlines()
    out = []
    for line in lines:
        style = draw(st.sampled_from(["plain", "plain", "spaces", "bare", "cadp", "blank"]))
        s, rest = line[1:].split(",", 1)
        label, t = rest[1:-1].rsplit(",", 1)
        label = label[:-1]
        if style == "blank":
            out.append("")
            out.append(line)
        elif style == "spaces":
            out.append(f'( {s} , "{label}" ,\t{t} )')
        elif style == "bare" and label.strip() == label and '"' not in label:
            out.append(f"({s},{label},{t})")
        elif style == "cadp" and label == "tau":
            out.append(f"({s},i,{t})")
        else:
            out.append(line)
    end = draw(st.sampled_from(["\n", "\r\n"]))
    text = end.join([head, *out]) + draw(st.sampled_from(["", end, end + end]))
    return ("\ufeff" if draw(st.booleans()) else "") + text


@settings(max_examples=150, deadline=None)
@given(text=aut_texts(), chunk=st.sampled_from([1, 2, 3, 1 << 15]))
def test_fast_reader_agrees_with_the_line_reader(text: str, chunk: int) -> None:
    with pytest.MonkeyPatch.context() as m:
        m.setattr(_aut_fast, "CHUNK", chunk)
        fast, lines = both(text)
    assert same_exactly(fast, lines)


def test_a_big_generated_file_agrees_with_the_line_reader(tmp_path: Path) -> None:
    rng = np.random.default_rng(5)
    n, m = 3000, 20000
    names = ("a", "tau", "p?1", "send(1,2)", "a label longer than eight bytes", "ok")
    src = rng.integers(0, n, m)
    lab = rng.integers(0, len(names) - 1, m)
    dst = rng.integers(0, n, m)
    rows = [f'({s},"{names[a]}",{t})' for s, a, t in zip(src, lab, dst, strict=True)]
    rows += [f'({s},"ok",{s})' for s in range(0, n, 7)]
    rows[5000] = f"( {src[5000]} , {names[lab[5000]]!r} ,{dst[5000]})".replace("'", '"')
    path = tmp_path / "big.aut"
    path.write_text(f"des (0, {len(rows)}, {n})\n" + "\n".join(rows) + "\n")
    fast = read_aut(path)
    ref = read_aut_lines(path.open())
    assert same_exactly(fast, ref)
    assert fast.num_transitions == m and int(np.count_nonzero(fast.status == OK)) == len(
        range(0, n, 7))


def test_round_trip_through_a_file(tmp_path: Path) -> None:
    lts = LTS.from_edges(3, [(0, "a?1", 1), (0, "tau", 2)], status=[0, OK, ABORT])
    path = tmp_path / "x.aut"
    write_aut(lts, path)
    assert path.read_text().splitlines() == [
        "des (0, 4, 3)",
        '(0,"a?1",1)',
        '(0,"tau",2)',
        '(1,"ok",1)',
        '(2,"abort",2)',
    ]
    assert same_lts(read_aut(str(path)), lts)


def test_unquoted_labels_and_cadp_tau() -> None:
    text = "des (1, 3, 3)\n(1, i, 0)\n(0, a !1 !2, 2)\n(2,ok,2)\n\n"
    for lts in both(text):
        assert lts.initial == 1
        assert sorted(lts.transitions()) == [(0, "a !1 !2", 2), (1, "tau", 0)]
        assert lts.status.tolist() == [0, 0, OK]


MALFORMED = [
    ("", 1, "no 'des' header"),
    ("\n\n", 2, "no 'des' header"),
    ("hello\n", 1, "expected 'des"),
    ('des (0, 1, 2)\n(0,"a",1\n', 2, "expected '\\(source"),
    ('des (0, 1, 2)\n(0,"a")\n', 2, "three fields"),
    ('des (0, 1, 2)\n(x,"a",1)\n', 2, "integers"),
    ('des (0, 1, 2)\n(0,"a",5)\n', 2, "out of range"),
    ('des (0, 2, 2)\n(0,"a",1)\n(0,"a",1)\n(1,"b",9)\n', 4, "state 9 is out of range"),
    ('des (0, 2, 2)\n(0,"a",1)\n', 2, "announces 2 transitions"),
    ('des (0, 2, 2)\n(0,"a",1)\n\n\n', 4, "announces 2 transitions"),
    ("des (3, 0, 2)\n", 1, "initial state 3"),
    ("des (0, 0, 0)\n", 1, "at least one state"),
    ('des (0, 1, 2)\n(0,"a,1)\n', 2, "badly quoted"),
    ('des (0, 1, 2)\n(0,"a"b",1)\n', 2, "badly quoted"),
    ('des (0, 1, 2)\n(0,"",1)\n', 2, "empty label"),
    ('des (0, 2, 2)\n(1,"ok",1)\n(1,"abort",1)\n', 3, "both ok and abort"),
    ('des (0, 3, 2)\n(1,"ok",1)\n(0,"a",1)\n(1,abort,1)\n', 4, "both ok and abort"),
    ("des (0, 1, 2)\n(0,a,99999999999999999999)\n", 2, "too large"),
    ("des (0, 1, " + "9" * 5000 + ")\n", 1, "too large"),
    ("des (0, 1, 99999999999)\n(0,a,1)\n", 1, "announces 99999999999 states"),
    ("des (0, 1, 300000000)\n(0,a,1)\n", 1, "announces 300000000 states"),
    ("des (0, 99999999999, 3)\n(0,a,1)\n", 2, "announces 99999999999 transitions"),
]


@pytest.mark.parametrize(("text", "line", "message"), MALFORMED)
def test_malformed_files(text: str, line: int, message: str) -> None:
    for reader in (read_aut, read_aut_lines):
        with pytest.raises(AutFormatError, match=message) as info:
            reader(io.StringIO(text))
        assert info.value.line == line
        assert str(info.value).startswith(f"line {line}:")
        assert isinstance(info.value, RSError) and isinstance(info.value, ValueError)


def test_isolated_states_up_to_the_limit_are_accepted() -> None:
    lts = read_aut(io.StringIO(f"des (0, 1, {ISOLATED_LIMIT + 3})\n(0,a,1)\n"))
    assert lts.num_states == ISOLATED_LIMIT + 3 and lts.num_transitions == 1


@pytest.mark.parametrize("seed", range(6))
def test_random_bytes_get_a_located_error(seed: int, tmp_path: Path) -> None:
    data = np.random.default_rng(seed).bytes(2048)
    path = tmp_path / "noise.aut"
    path.write_bytes(data)
    with pytest.raises(AutFormatError) as info:
        read_aut(path)
    assert 1 <= info.value.line <= data.count(b"\n") + 1


def test_bytes_that_are_not_utf8_are_located(tmp_path: Path) -> None:
    path = tmp_path / "latin.aut"
    path.write_bytes(b'des (0, 2, 2)\n(0,"a",1)\n(1,"caf\xe9",0)\n')
    with pytest.raises(AutFormatError, match="not UTF-8") as info:
        read_aut(path)
    assert info.value.line == 3
    path.write_bytes(b"des (0, 1, 2)\xff\n")
    with pytest.raises(AutFormatError, match="not UTF-8") as info:
        read_aut(path)
    assert info.value.line == 1


def test_a_binary_file_object_and_a_byte_order_mark() -> None:
    lts = read_aut(io.BytesIO(b'\xef\xbb\xbfdes (0, 1, 2)\r\n(0,"a",1)\r\n'))
    assert list(lts.transitions()) == [(0, "a", 1)]


def test_unwritable_labels() -> None:
    with pytest.raises(ValueError, match="reserved"):
        write_aut(LTS.from_edges(1, [(0, "ok", 0)]), io.StringIO())
    with pytest.raises(ValueError, match="cannot be written"):
        write_aut(LTS.from_edges(1, [(0, 'say "hi"', 0)]), io.StringIO())
    with pytest.raises(TypeError, match="path_or_file"):
        write_aut(LTS.from_edges(1, []), 42)  # type: ignore[arg-type]
    with pytest.raises(TypeError, match="path_or_file"):
        read_aut(42)


def reference_text(lts: LTS) -> str:
    """The .aut text written one line at a time (what the vectorised writer must give)."""
    ended = [s for s in range(lts.num_states) if lts.status[s] != 0]
    lines = [f"des ({lts.initial}, {lts.num_transitions + len(ended)}, {lts.num_states})"]
    lines += [f'({s},"{a}",{t})' for s, a, t in lts.transitions()]
    lines += [f'({s},"{"ok" if lts.status[s] == OK else "abort"}",{s})' for s in ended]
    return "\n".join(lines) + "\n"


@settings(max_examples=80, deadline=None)
@given(ltss(max_states=30, max_transitions=60, labels=LABELS, quiet_ends=True),
       st.sampled_from([1, 2, 7, 1 << 16]))
def test_the_vectorised_writer_writes_what_the_line_writer_would(lts: LTS, chunk: int) -> None:
    from robotschemas.equivalence import _aut_write

    with pytest.MonkeyPatch.context() as m:
        m.setattr(_aut_write, "CHUNK", chunk)
        text, raw = io.StringIO(), io.BytesIO()
        write_aut(lts, text)
        write_aut(lts, raw)
    assert text.getvalue() == reference_text(lts) == raw.getvalue().decode()


def test_big_state_numbers_are_written_in_full() -> None:
    from robotschemas.equivalence._aut_write import aut_chunks

    big = 10**12 + 7
    text = b"".join(aut_chunks(0, big + 1, np.array([big, 9, 10, 0]), np.array([0, 0, 0, 0]),
                               np.array([0, 99, 100, 10**17]), ["x"])).decode()
    assert text.splitlines() == [f"des (0, 4, {big + 1})", f'({big},"x",0)', '(9,"x",99)',
                                 '(10,"x",100)', f'(0,"x",{10**17})']
