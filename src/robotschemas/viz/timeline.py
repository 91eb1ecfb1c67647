"""Timeline pictures of kernel runs: who lived when, how it ended, what it read and wrote.

One row per place in the plan (a schema instance or primitive in the text); each
activation is a bar from its creation to its end, coloured by how it ended (ok, abort,
killed, error, or still running when the run stopped).  Activations that overlap in time
(the copies of ``::``) get lanes of their own.  Reads are drawn as down triangles and
writes as up triangles on the bar; the environment's writes of inputs and reads of
outputs have a lane of their own at the bottom, with their values.  Notes (``ctx.log``,
abort messages) and errors are stars on the bar with their text, and the title says
why the run ended.  The rows of a distributed run (``docs/distributed.md``) are grouped
in one lane per node, headed by the node's name.  Drawn with
matplotlib's Agg canvas (no display, no global pyplot state); the file's extension
picks the format (``.svg``, ``.png``, ``.pdf``).

Examples
--------
>>> from robotschemas.kernel import run
>>> r = run("port a\\nT = DELAY[2] ; IN[a]<v>", "T", inputs=["a=1@3"])
>>> rows = timeline_rows(r.trace)
>>> [(row.label, [(round(b.start), round(b.end), b.how) for b in row.bars]) for row in rows]
[('T', [(0, 3, 'ok')]), ('DELAY[2]', [(0, 2, 'ok')]), ('IN[a]<v>', [(2, 3, 'ok')])]
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ..errors import RSError

__all__ = ["Bar", "Row", "draw_timeline", "note_text", "place_labels", "port_signals",
           "timeline_rows"]

COLOURS = {
    "ok": "#4caf50",
    "abort": "#e53935",
    "killed": "#fb8c00",
    "error": "#8e0000",
    "stopped": "#9e9e9e",
    "running": "#9e9e9e",
}


@dataclass
class Bar:
    id: int
    label: str
    start: float
    end: float
    how: str  # ok | abort | killed | error | stopped
    lane: int = 0
    reads: list[tuple[float, str]] = field(default_factory=list)
    writes: list[tuple[float, str]] = field(default_factory=list)
    #: ``ctx.log`` notes, abort messages and errors, with their times
    notes: list[tuple[float, str]] = field(default_factory=list)


@dataclass
class Row:
    site: int
    label: str
    depth: int
    bars: list[Bar] = field(default_factory=list)
    lanes: int = 1
    parent: int | None = None  # the row of the enclosing instance
    node: str | None = None  # the node it runs on (a distributed run's trace)


def _show(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return f"{v:.3g}"
    return str(v)


def timeline_rows(trace: Any) -> list[Row]:
    """The rows of the picture (one per place in the plan), in order of first use."""
    events = trace.events() if hasattr(trace, "events") else trace["events"]
    header = trace.header if hasattr(trace, "header") else trace
    end_time = float(header.get("time", 0.0) or 0.0)
    sites = list(header.get("sites", []) or [])
    rows: dict[int, Row] = {}
    bars: dict[int, Bar] = {}
    depth: dict[int, int] = {}
    site_of: dict[int, int] = {}
    for e in events:
        kind = e["kind"]
        if kind == "create":
            pid = e["id"]
            parent = e.get("parent")
            depth[pid] = depth.get(parent, -1) + 1 if parent is not None else 0
            site = int(e.get("site", pid))
            site_of[pid] = site
            row = rows.get(site)
            if row is None:
                text = sites[site] if 0 <= site < len(sites) else e.get("label", e["name"])
                row = rows[site] = Row(site, str(text), depth[pid],
                                       parent=site_of.get(parent) if parent is not None
                                       else None)
            bar = Bar(pid, str(e.get("label", "")), float(e["t"]), end_time, "running")
            bars[pid] = bar
            row.bars.append(bar)
        elif kind == "end":
            ended = bars.get(e["id"])
            if ended is not None:
                ended.end = float(e["t"])
                cause = e.get("cause", "self")
                status = e.get("status", "ok")
                ended.how = ("killed" if cause == "killed" else "error" if cause == "error"
                             else "stopped" if status == "stopped" else str(status))
        elif kind in ("read", "write"):
            marked = bars.get(e["id"])
            if marked is not None:
                item = (float(e["t"]), f"{e['port']}={_show(e['value'])}")
                (marked.reads if kind == "read" else marked.writes).append(item)
        elif kind in ("note", "error"):
            marked = bars.get(e["id"])
            if marked is not None:
                marked.notes.append((float(e["t"]), note_text(e)))
        elif kind == "stop":
            end_time = float(e["t"])
    for bar in bars.values():
        if bar.how == "running":
            bar.end = max(bar.end, end_time)
    for row in rows.values():
        ends: list[float] = []
        for bar in row.bars:
            for lane, last in enumerate(ends):
                if bar.start >= last:
                    bar.lane = lane
                    ends[lane] = max(bar.end, bar.start)
                    break
            else:
                bar.lane = len(ends)
                ends.append(max(bar.end, bar.start))
        row.lanes = max(1, min(len(ends), 4))
        for bar in row.bars:
            bar.lane = min(bar.lane, 3)
    children: dict[int | None, list[Row]] = {}
    for row in rows.values():
        key = row.parent if row.parent in rows and row.parent != row.site else None
        children.setdefault(key, []).append(row)
    ordered: list[Row] = []
    seen: set[int] = set()

    def visit(row: Row) -> None:
        if row.site in seen:
            return
        seen.add(row.site)
        ordered.append(row)
        for child in children.get(row.site, []):
            visit(child)

    for row in children.get(None, []):
        visit(row)
    ordered += [r for r in rows.values() if r.site not in seen]
    return _by_node(ordered, rows, header.get("nodes"))


def _by_node(ordered: list[Row], rows: dict[int, Row], nodes: Any) -> list[Row]:
    """A distributed run's rows grouped by node (the header's ``nodes``, each with the
    sites placed on it): a row runs on the node of its nearest placed enclosing site,
    or of its own, else on the coordinator (the first node)."""
    if not nodes:
        return ordered
    names = [str(n["name"]) for n in nodes]
    placed = {int(s): str(n["name"]) for n in nodes for s in n.get("sites", [])}
    for row in ordered:
        at, seen = row, set()
        while at.site not in placed and at.parent in rows and at.parent not in seen:
            seen.add(at.site)
            at = rows[at.parent]
        row.node = placed.get(at.site, names[0])
    rank = {n: i for i, n in enumerate(names)}
    return sorted(ordered, key=lambda r: rank.get(r.node or "", len(rank)))


def note_text(e: dict[str, Any], n: int = 40) -> str:
    """The text a timeline shows for a note or an error event (its first line).

    >>> note_text({"kind": "note", "message": "abort: no ball in view"})
    'abort: no ball in view'
    >>> note_text({"kind": "error", "message": "RuntimeError: jammed\\nmore"})
    'error: RuntimeError: jammed'
    """
    lines = str(e.get("message", "")).splitlines()
    text = lines[0] if lines else ""
    if e["kind"] == "error":
        text = f"error: {text}"
    return _clip(text, n)


def place_labels(items: list[tuple[float, str]], units_per_char: float, levels: int = 2,
                 gap_chars: float = 1.0) -> tuple[list[tuple[float, str, int]], int]:
    """Give each label ``(t, text)`` a level so that labels on one level do not overlap.

    A label starts at ``t`` and is ``len(text) * units_per_char`` wide; it takes the
    lowest level where it starts after the previous label there ends (plus a gap).
    Labels that fit on no level are left out: returns the placed labels
    ``(t, text, level)`` and how many were left out.

    Examples
    --------
    >>> placed, dropped = place_labels([(1.0, "q!1"), (1.0, "r!1"), (1.05, "s!0")], 0.1)
    >>> placed, dropped
    ([(1.0, 'q!1', 0), (1.0, 'r!1', 1)], 1)
    >>> place_labels([(0.0, "a=1"), (5.0, "a=2")], 0.1)[0]
    [(0.0, 'a=1', 0), (5.0, 'a=2', 0)]
    """
    ends = [float("-inf")] * levels
    placed: list[tuple[float, str, int]] = []
    dropped = 0
    for t, text in sorted(items, key=lambda x: (x[0], x[1])):
        for level in range(levels):
            if t >= ends[level]:
                ends[level] = t + (len(text) + gap_chars) * units_per_char
                placed.append((t, text, level))
                break
        else:
            dropped += 1
    return placed, dropped


def port_signals(trace: Any, min_points: int = 8, max_ports: int = 4
                 ) -> dict[str, list[tuple[float, float]]]:
    """Numeric values written on ports, per port name, for ports written often."""
    events = trace.events() if hasattr(trace, "events") else trace["events"]
    found: dict[str, list[tuple[float, float]]] = {}
    for e in events:
        if e["kind"] in ("write", "input") and isinstance(e["value"], int | float) \
                and not isinstance(e["value"], bool):
            found.setdefault(str(e["port"]), []).append((float(e["t"]), float(e["value"])))
    busy = [p for p, pts in found.items() if len(pts) >= min_points]
    return {p: found[p] for p in busy[:max_ports]}


def draw_timeline(trace: Any, path: str | Path, *, title: str | None = None,
                  max_rows: int = 40, width: float = 11.0,
                  signals: dict[str, list[tuple[float, float]]] | None = None) -> None:
    """Draw the timeline of ``trace`` (a :class:`~robotschemas.kernel.Trace` or its JSON)
    into ``path``.  Ports written often with numbers get a panel of their values over
    time on top; ``signals`` adds curves of your own (e.g. from the simulated world)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    header = trace.header if hasattr(trace, "header") else trace
    events = trace.events() if hasattr(trace, "events") else trace["events"]
    rows = timeline_rows(trace)
    hidden = max(0, len(rows) - max_rows)
    rows = rows[:max_rows]
    env = [e for e in events if e["kind"] in ("input", "output")]
    env_notes = [e for e in events if e["kind"] in ("note", "error") and not e["id"]]
    end_time = float(header.get("time", 0.0) or 0.0)
    span = max([end_time, *(b.end for r in rows for b in r.bars), 1.0])
    lane_h = 0.8
    heads = _node_heads(rows)
    heights = [r.lanes * lane_h + 0.4 for r in rows] + ([1.2] if env or env_notes else [])
    heights += [0.7] * len(heads)
    total = sum(heights) or 1.0
    curves = dict(port_signals(trace))
    curves.update(signals or {})
    top_h = 2.6 if curves else 0.0
    fig = Figure(figsize=(width, min(2.0 + 0.42 * total + top_h, 44.0)))
    FigureCanvasAgg(fig)
    if curves:
        grid = fig.add_gridspec(2, 1, height_ratios=[top_h, 0.42 * total + 1.0], hspace=0.08)
        panel = fig.add_subplot(grid[0])
        ax = fig.add_subplot(grid[1], sharex=panel)
        for key, pts in curves.items():
            pts = sorted(pts)
            panel.step([t for t, _ in pts], [v for _, v in pts], where="post", label=key,
                       linewidth=1.1)
        panel.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.0, 1.0), frameon=False)
        panel.grid(color="#eceff1", linewidth=0.6)
        panel.tick_params(labelbottom=False, labelsize=7)
        panel.set_ylabel("values", fontsize=7)
    else:
        ax = fig.add_subplot(1, 1, 1)
    y = 0.0
    ticks, labels = [], []
    longest = 11
    # data units per character of a 6-point label, for placing labels apart
    per_char = 0.046 * span * 1.04 / max(1.0, 0.72 * width)
    dropped = 0
    reads_x: list[float] = []
    reads_y: list[float] = []
    writes_x: list[float] = []
    writes_y: list[float] = []
    notes_x: list[float] = []
    notes_y: list[float] = []
    for i, (row, h) in enumerate(zip(rows, heights, strict=False)):
        if i in heads:  # a distributed run: the node's lane begins
            if y > 0:
                ax.axhline(y, color="#546e7a", linewidth=0.8)
            ticks.append(y + 0.35)
            labels.append(f"node {heads[i]}")
            y += 0.7
        row_top = y
        for bar in row.bars:
            by = row_top + 0.2 + bar.lane * lane_h
            colour = COLOURS.get(bar.how, "#9e9e9e")
            width_ = bar.end - bar.start
            if width_ <= 1e-9:
                ax.plot([bar.start], [by + lane_h / 2], marker="D", color=colour,
                        markersize=5, zorder=3)
            else:
                ax.broken_barh([(bar.start, width_)], (by + 0.08, lane_h - 0.16),
                               facecolors=colour, edgecolor="#37474f", linewidth=0.4,
                               hatch="//" if bar.how == "stopped" else None, alpha=0.9)
            if width_ > 0.06 * span and bar.label and bar.label != row.label \
                    and len(row.bars) <= 12:
                room = max(4, int(width_ / span * width * 13))
                ax.text(bar.start + 0.01 * span, by + lane_h / 2, _clip(bar.label, room),
                        fontsize=6, va="center", color="#102027", clip_on=True)
            if bar.how == "killed":
                ax.plot([bar.end], [by + lane_h / 2], marker="x", color="#37474f",
                        markersize=6, zorder=4)
            mid = by + lane_h / 2
            reads_x += [t for t, _ in bar.reads]
            reads_y += [mid] * len(bar.reads)
            writes_x += [t for t, _ in bar.writes]
            writes_y += [mid] * len(bar.writes)
            notes_x += [t for t, _ in bar.notes]
            notes_y += [mid] * len(bar.notes)
        for lane in range(row.lanes):  # labels of a lane: all its bars together
            mid = row_top + 0.2 + lane * lane_h + lane_h / 2
            marks = [m for bar in row.bars if bar.lane == lane
                     for m in bar.notes + bar.reads + bar.writes]
            # labels near the right edge read leftwards (placed on mirrored times)
            right = [(span - t, text) for t, text in marks if t > 0.7 * span]
            placed, left_out = place_labels([m for m in marks if m[0] <= 0.7 * span],
                                            per_char)
            placed_r, left_out_r = place_labels(right, per_char)
            dropped += left_out + left_out_r
            for t, text, level in placed:
                ax.annotate(text, (t, mid), xytext=(2, 4 + 7 * level),
                            textcoords="offset points", fontsize=6, color="#263238")
            for t, text, level in placed_r:
                ax.annotate(text, (span - t, mid), xytext=(-2, 4 + 7 * level),
                            textcoords="offset points", fontsize=6, color="#263238",
                            ha="right")
        ticks.append(row_top + h / 2)
        labels.append("  " * min(row.depth, 6) + _clip(row.label))
        longest = max(longest, len(labels[-1]))
        y += h
    if env or env_notes:
        mid = y + 0.6
        for e in env:
            is_in = e["kind"] == "input"
            ax.plot([e["t"]], [mid], marker=">" if is_in else "<",
                    color="#1565c0" if is_in else "#6a1b9a", markersize=6, zorder=3)
        texts = [(float(e["t"]), f"{e['port']}{'?' if e['kind'] == 'input' else '!'}"
                  f"{_show(e['value'])}") for e in env]
        texts += [(float(e["t"]), note_text(e)) for e in env_notes]
        notes_x += [float(e["t"]) for e in env_notes]
        notes_y += [mid] * len(env_notes)
        placed, left_out = place_labels(texts, per_char, levels=3)
        dropped += left_out
        for t, text, level in placed:
            ax.annotate(text, (t, mid), xytext=(4, (4, 11, -11)[level]),
                        textcoords="offset points", fontsize=6, color="#263238")
        ticks.append(mid)
        labels.append("environment")
        y += 1.2
    if reads_x:
        ax.scatter(reads_x, reads_y, marker="v", s=14, color="#1e88e5", zorder=5,
                   linewidths=0)
    if writes_x:
        ax.scatter(writes_x, writes_y, marker="^", s=14, color="#8e24aa", zorder=5,
                   linewidths=0)
    if notes_x:
        ax.scatter(notes_x, notes_y, marker="*", s=30, color="#263238", zorder=6,
                   linewidths=0)
    ax.set_ylim(y, 0)
    ax.set_xlim(-0.02 * span, span * 1.02)
    ax.set_yticks(ticks)
    ax.set_yticklabels(labels, fontsize=7, family="monospace")
    for tick_label in ax.get_yticklabels():
        tick_label.set_horizontalalignment("left")
    ax.tick_params(axis="y", pad=4.3 * longest + 4, length=0)
    ax.set_xlabel("time (units)" + ("" if header.get("clock") != "realtime" else
                                    f", 1 unit = {header.get('time_scale')} s"))
    ax.grid(axis="x", color="#eceff1", linewidth=0.6)
    ax.set_axisbelow(True)
    name = header.get("definition") or header.get("term") or "run"
    status = header.get("status", "?")
    heading = title or (f"{name}: {status} at t={end_time:g} (seed {header.get('seed', 0)}, "
                        f"{header.get('clock', 'virtual')} time{_nodes_note(header)})")
    reason = str(header.get("reason") or "")
    if reason and reason != "until" and title is None:
        heading += f"\n{'why' if header.get('cause') else 'stopped'}: {_clip(reason, 130)}"
    if hidden:
        heading += f"; {hidden} more rows not shown"
    if dropped:
        heading += f"; {dropped} labels left out where they would overlap"
    (fig.axes[0] if curves else ax).set_title(heading, fontsize=9)
    handles: list[Any] = [Patch(color=COLOURS[k], label=k)
                          for k in ("ok", "abort", "killed", "error", "stopped")]
    handles += [Line2D([], [], marker="v", linestyle="", color="#1e88e5", label="read"),
                Line2D([], [], marker="^", linestyle="", color="#8e24aa", label="write"),
                Line2D([], [], marker="*", linestyle="", color="#263238", label="note")]
    ax.legend(handles=handles, fontsize=6, loc="upper left", bbox_to_anchor=(1.0, 1.0),
              frameon=False)
    if not curves:
        fig.tight_layout()
    else:
        fig.subplots_adjust(left=0.03 + 0.0065 * longest, right=0.88, top=0.95, bottom=0.06)
    try:
        fig.savefig(str(path))
    except (OSError, ValueError) as e:
        raise RSError(f"cannot write {path}: {e}") from None


def _nodes_note(header: Any) -> str:
    nodes = header.get("nodes")
    return f", {len(nodes)} nodes" if nodes else ""


def _node_heads(rows: list[Row]) -> dict[int, str]:
    """Where each node's lane begins (row index -> node), for rows grouped by node."""
    heads: dict[int, str] = {}
    last = None
    for i, row in enumerate(rows):
        if row.node is not None and row.node != last:
            heads[i] = row.node
            last = row.node
    return heads


def _clip(text: str, n: int = 34) -> str:
    return text if len(text) <= n else text[: n - 1] + "…"
