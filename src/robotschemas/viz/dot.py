"""DOT text for LTSs, written directly; the ``dot`` program is called only to render.

Ended states are drawn as double circles (green for ok, red for abort) and, as every
edge-only format does here (docs/semantics.md section 1), carry a self-loop labelled
``ok`` or ``abort``.

Examples
--------
>>> from ..semantics.lts import LTS, OK, RUNNING
>>> lts = LTS.from_edges(2, [(0, "a?1", 1)], status=[RUNNING, OK])
>>> print(lts_to_dot(lts, name="demo"))  # doctest: +ELLIPSIS
digraph "demo" {
...
  s0 -> s1 [label="a?1"];
  s1 -> s1 [label="ok", style=dashed];
}
"""

from __future__ import annotations

import shutil
import subprocess
from collections.abc import Callable

from ..errors import RSError
from ..semantics.lts import ABORT, LTS, OK

__all__ = ["LARGE_PICTURE", "DotUnavailable", "large_picture_note", "lts_to_dot", "render_svg",
           "without_tau"]

MAX_DRAWN_STATES = 2_000


class DotUnavailable(RSError):
    """Graphviz's ``dot`` is not installed."""


def _quote(text: str) -> str:
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'


def lts_to_dot(lts: LTS, name: str = "lts",
               describe: Callable[[int], str] | None = None) -> str:
    """DOT text of ``lts``; ``describe(state)`` gives optional state tooltips/labels."""
    if lts.num_states > MAX_DRAWN_STATES:
        raise RSError(f"the LTS has {lts.num_states} states; drawing is limited to "
                      f"{MAX_DRAWN_STATES} (export .aut instead)")
    lines = [f"digraph {_quote(name)} {{", "  rankdir=LR;",
             '  node [shape=circle, fontname="Helvetica", fontsize=10, width=0.3];',
             '  edge [fontname="Helvetica", fontsize=9];',
             '  start [shape=point, width=0.08];', f"  start -> s{lts.initial};"]
    for s in range(lts.num_states):
        st = int(lts.status[s])
        attrs = [f"label={_quote(str(s))}"]
        if describe is not None:
            attrs.append(f"tooltip={_quote(describe(s))}")
        if st == OK:
            attrs += ["shape=doublecircle", 'color="#1a7f37"', 'fontcolor="#1a7f37"']
        elif st == ABORT:
            attrs += ["shape=doublecircle", 'color="#cf222e"', 'fontcolor="#cf222e"']
        lines.append(f"  s{s} [{', '.join(attrs)}];")
    for s, label, t in lts.transitions():
        style = ', color="#888888"' if label in ("tau", "tick") else ""
        lines.append(f"  s{s} -> s{t} [label={_quote(label)}{style}];")
    for s in range(lts.num_states):
        st = int(lts.status[s])
        if st in (OK, ABORT):
            word = "ok" if st == OK else "abort"
            lines.append(f"  s{s} -> s{s} [label={_quote(word)}, style=dashed];")
    lines.append("}")
    return "\n".join(lines)


def render_svg(dot_text: str) -> str:
    """Render DOT text to SVG text with graphviz's ``dot``."""
    exe = shutil.which("dot")
    if exe is None:
        raise DotUnavailable(
            "graphviz's `dot` is not installed, so no SVG can be drawn; install the "
            "Debian package graphviz (`make setup` does it where it can) or use --dot")
    proc = subprocess.run([exe, "-Tsvg"], input=dot_text, capture_output=True, text=True,
                          timeout=120, check=False)
    if proc.returncode != 0:
        raise RSError(f"dot failed: {proc.stderr.strip()[:200]}")
    return proc.stdout


#: past this many states a picture whose labels are mostly ``tau`` is hard to read
LARGE_PICTURE = 40


def large_picture_note(lts: LTS, hide_tau_available: bool = False) -> str | None:
    """A sentence for the user when the picture of ``lts`` will be hard to read.

    >>> from ..semantics.lts import LTS
    >>> large_picture_note(LTS.from_edges(2, [(0, "tau", 1)])) is None
    True
    >>> big = LTS.from_edges(50, [(i, "tau", i + 1) for i in range(49)])
    >>> print(large_picture_note(big, hide_tau_available=True))  # doctest: +ELLIPSIS
    the picture has 50 states and 49 transitions (100% tau), ...; --hide-tau draws ...
    """
    n, m = lts.num_states, lts.num_transitions
    if n <= LARGE_PICTURE:
        return None
    tau = lts.label_id("tau")
    share = float((lts.lab == tau).mean()) if m and tau >= 0 else 0.0
    text = (f"the picture has {n} states and {m} transitions ({share:.0%} tau), more than "
            f"a reader can follow past {LARGE_PICTURE} states")
    if hide_tau_available:
        return text + "; --hide-tau draws the branching-minimised LTS instead"
    return text


def without_tau(lts: LTS) -> LTS:
    """The branching-minimised ``lts``: what a picture with ``--hide-tau`` draws.

    Inert ``tau`` steps (those that change nothing observable, statuses included) are
    gone; the ``tau`` steps that remain decide something (a choice, an end).

    >>> from ..semantics.lts import LTS, OK
    >>> lts = LTS.from_edges(4, [(0, "tau", 1), (1, "tau", 2), (2, "a", 3)],
    ...                      status=[0, 0, 0, OK])
    >>> small = without_tau(lts)
    >>> small.num_states, list(small.transitions())
    (2, [(0, 'a', 1)])
    """
    from ..equivalence.minimize import minimize

    return minimize(lts, "branching")
