"""The robot examples of ``examples/robots`` run in virtual time, with their timelines.

``python -m robotschemas.kernel.demo [OUTDIR]`` runs them all and writes one timeline
per run (SVG and PNG) into OUTDIR (default ``out/robots``); :func:`run_examples` is the
same for programs (``make demo`` calls it).
"""

from __future__ import annotations

import sys
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ..errors import RSError
from .run import RunResult, run_file

__all__ = ["EXAMPLES", "Example", "examples_dir", "main", "run_example", "run_examples",
           "write_pages"]

Signals = dict[str, list[tuple[float, float]]]


def _servo(world: Any) -> Signals:
    joint = world.joints[1]
    return {"angle (world)": [(t, a) for t, a, _ in joint.history]}


def _trays(world: Any) -> Signals:
    done = sorted(t for t, _, _ in world.done)
    return {"assemblies done": [(0.0, 0.0)] + [(t, float(i + 1)) for i, t in enumerate(done)]}


def _height(world: Any) -> Signals:
    return {"effector height": [(0.0, 1.0), *world.track]}


@dataclass(frozen=True)
class Example:
    """One run of one example plan."""

    name: str
    plan: str  # file in examples/robots
    definition: str
    schemas: str
    seed: int = 0
    until: float | None = None
    inputs: tuple[str, ...] = ()
    about: str = ""
    signals: Callable[[Any], Signals] | None = field(default=None, compare=False)


EXAMPLES: tuple[Example, ...] = (
    Example("servo", "servo.rs", "Servo", "servo.py", about="(7) joint servo to 1 rad; "
            "the goal condition ends it", signals=_servo),
    Example("servo-track", "servo.rs", "Track", "servo.py", about="(7) following two "
            "set-points for 40 units", signals=_servo),
    Example("acquire", "acquire.rs", "Tidy", "acquire.py", about="(11) locate and grasp "
            "two cups and a box; no ball"),
    Example("compliant-29-contact", "compliant.rs", "Plan29", "compliant.py", seed=1,
            about="(29) clear way: the goal ends it all", signals=_height),
    Example("compliant-29-obstacle", "compliant.rs", "Plan29", "compliant.py", seed=0,
            about="(29) an obstacle: the invariant aborts it all", signals=_height),
    Example("compliant-14-dangling", "compliant.rs", "Plan14", "compliant.py", seed=1,
            until=15, about="(14) clear way: IT is left dangling", signals=_height),
    Example("machine-24", "machine.rs", "Machine24", "machine.py", about="(24) held for "
            "3, lit for 3"),
    Example("machine-25", "machine.rs", "Machine25", "machine.py", about="(25) the same, "
            "one Button (Definition 7)"),
    Example("sleeper-26", "sleeper.rs", "Sleeper26", "sleeper.py", about="(26) plays for "
            "the dial's value"),
    Example("sleeper-30", "sleeper.rs", "Sleeper30", "sleeper.py", until=30,
            about="(30) a second press resets it"),
    Example("alarm", "alarm.rs", "Alarm", "alarm.py", about="(37) rings 2 every 7 until "
            "cancelled at 30"),
    Example("trays-35", "trays.rs", "Line35", "trays.py", about="(35) one robot, one tray "
            "at a time; ends abort by design (Tray aborts when the feed is over)",
            signals=_trays),
    Example("trays-36", "trays.rs", "Line36", "trays.py", about="(36) two robots at once; "
            "ends abort by design (Tray aborts when the feed is over)", signals=_trays),
)


def examples_dir() -> Path:
    """``examples/robots`` of the source tree."""
    here = Path(__file__).resolve()
    for base in here.parents:
        candidate = base / "examples" / "robots"
        if candidate.is_dir():
            return candidate
    raise RSError("examples/robots not found (run from a source checkout)")


def run_example(ex: Example, folder: Path | None = None) -> RunResult:
    """Run one example (no pictures)."""
    folder = folder or examples_dir()
    return run_file(folder / ex.plan, ex.definition, schemas=str(folder / ex.schemas),
                    seed=ex.seed, until=ex.until, inputs=list(ex.inputs))


def run_examples(outdir: str | Path, *, names: Sequence[str] | None = None,
                 formats: Sequence[str] = ("svg", "png"),
                 folder: Path | None = None) -> list[tuple[str, str, float, int]]:
    """Run the examples (all, or those in ``names``) in virtual time and draw their
    timelines into ``outdir``; returns ``(name, status, end time, events)`` per run."""
    from ..viz.timeline import draw_timeline

    out = Path(outdir)
    out.mkdir(parents=True, exist_ok=True)
    results = []
    for ex in EXAMPLES:
        if names is not None and ex.name not in names:
            continue
        r = run_example(ex, folder)
        signals = ex.signals(r.world) if ex.signals is not None and r.world else None
        for fmt in formats:
            draw_timeline(r.trace, out / f"{ex.name}.{fmt}", signals=signals,
                          title=f"{ex.name}: {ex.definition} {r.status} at t={r.time:g}"
                          f" (seed {ex.seed}) - {ex.about}")
        results.append((ex.name, r.status, r.time, r.events))
    return results


def write_pages(outdir: str | Path, images: str | Path | None = None, *,
                names: Sequence[str] | None = None, folder: Path | None = None
                ) -> tuple[list[Path], str]:
    """Write each example's page for the browser (``rs view``) into ``outdir``; with
    ``images``, also a screenshot of each (``view-NAME.png``) taken in headless
    Chromium.  Returns the pages and a note (why there are no screenshots, if not)."""
    from ..viz.web.browser import browser_missing, screenshots
    from ..viz.web.page import trace_page, write_page

    out = Path(outdir)
    out.mkdir(parents=True, exist_ok=True)
    folder = folder or examples_dir()
    pages: list[Path] = []
    for ex in EXAMPLES:
        if names is not None and ex.name not in names:
            continue
        r = run_example(ex, folder)
        page = out / f"{ex.name}.html"
        title = f"{ex.definition} (examples/robots/{ex.plan}, seed {ex.seed}): {ex.about}"
        write_page(page, trace_page(r.trace, program=str(folder / ex.plan), title=title))
        pages.append(page)
    if images is None:
        return pages, ""
    missing = browser_missing()
    if missing is not None:
        return pages, f"no screenshots: headless chromium {missing}"
    shots = Path(images)
    shots.mkdir(parents=True, exist_ok=True)
    screenshots([(p, shots / f"view-{p.stem}.png") for p in pages])
    return pages, ""


def main(argv: Sequence[str] | None = None) -> int:
    args = list(sys.argv[1:] if argv is None else argv)
    outdir = Path(args[0]) if args else Path("out") / "robots"
    try:
        rows = run_examples(outdir)
    except RSError as e:
        print(f"demo: error: {e}", file=sys.stderr)
        return 2
    width = max(len(n) for n, *_ in rows)
    print(f"{'example':{width}}  {'status':8} {'time':>8} {'events':>7}")
    for name, status, t, events in rows:
        print(f"{name:{width}}  {status:8} {t:8.2f} {events:7d}")
    print(f"timelines in {outdir}/")
    return 0


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
