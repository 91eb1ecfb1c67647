"""Benchmark of the browser view (``rs view``) in headless Chromium.

Runs of about 10^4 and 10^5 events: a pipeline of ``--relays`` relays
``R_i = IN[p_i-1]<v> :; OUT[p_i, v]`` fed one value per time unit by a source
automaton (every value starts and ends instances in every relay, and every transfer
between them is an arrow), stopped at exactly N events by the event limit.

Figures (median of ``--repeat`` page loads, default 3):

* **page size**: the bytes of the one self-contained HTML file;
* **time to first render**: from the start of navigation to the end of the page's first
  drawing (``performance.now()`` when the view has built its model, tree, panels and
  drawn the timeline once), in headless Chromium from a ``file://`` URL;
* **scrubbing**: the time of one step of the selection (what an arrow key does: every
  tree row's status, the ports, the bindings and the event list updated, the canvas
  redrawn, and the layout that causes), over ``--steps`` steps from the middle of the
  10^5-event run; target: under 100 ms per step (median and worst step).

The reference is the static timeline picture of the same trace (``rs run
--timeline``, matplotlib, SVG): its file size and the time to draw it, measured in the
same run for the runs up to ``--picture-upto`` events (at 10^5 events it takes about
ten minutes).  Without Chromium (Debian's ``chromium`` and ``chromium-driver``) the
benchmark says so and measures nothing.

Run with ``python -m bench --only view`` (``--sizes``, ``--repeat``, ``--steps``).
"""

from __future__ import annotations

import argparse
import statistics
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

TARGET_STEP_MS = 100.0


def source(relays: int) -> str:
    ports = ", ".join(f"p{i}" for i in range(relays + 1))
    rs = "\n".join(f"R{i} = IN[p{i - 1}]<v> :; OUT[p{i}, v]" for i in range(1, relays + 1))
    names = ", ".join(f"R{i}" for i in range(1, relays + 1))
    return f"""port {ports}
automaton Src()(p0) {{ initial s[0]
    s[i] -> t[i] : p0!(i % 4)
    t[i] -> s[i + 1] : tick }}
{rs}
Sink = IN[p{relays}]<w> :; NULL
Pipe = (Src, {names}, Sink)
"""


def make_run(relays: int, events: int) -> Any:
    from robotschemas.kernel import run

    r = run(source(relays), "Pipe", max_events=events)
    return r


def _load(driver: Any, url: str) -> float:
    from selenium.webdriver.support.ui import WebDriverWait

    driver.get("about:blank")
    driver.get(url)
    WebDriverWait(driver, 120).until(lambda d: d.execute_script(
        "return !!(window.RSVIEW && window.RSVIEW.ready)"))
    return float(driver.execute_script("return RSVIEW.firstRender"))


def main(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(prog="python -m bench --only view")
    ap.add_argument("--sizes", default="10000,100000", help="events per run, comma-separated")
    ap.add_argument("--relays", type=int, default=4, help="relays in the pipeline")
    ap.add_argument("--repeat", type=int, default=3, help="page loads per figure (median)")
    ap.add_argument("--steps", type=int, default=200, help="scrubbing steps measured")
    ap.add_argument("--picture-upto", type=int, default=20_000,
                    help="draw the matplotlib timeline for runs up to this many events "
                    "(it takes minutes past that)")
    ap.add_argument("--target", type=float, default=TARGET_STEP_MS,
                    help="milliseconds per scrubbing step that PASS")
    args = ap.parse_args(argv)

    from robotschemas.viz.timeline import draw_timeline
    from robotschemas.viz.web.browser import browser_missing, chromium
    from robotschemas.viz.web.page import trace_page, write_page

    missing = browser_missing()
    if missing is not None:
        print(f"bench_view: skipped, headless chromium {missing}")
        return 0
    sizes = [int(s) for s in args.sizes.split(",") if s.strip()]
    code = 0
    with tempfile.TemporaryDirectory(prefix="rs-bench-view-") as tmp, \
            chromium(1400, 900, timeout=300) as driver:
        print(f"view benchmark: pipeline of {args.relays} relays, one value per time unit; "
              f"median of {args.repeat} loads in headless chromium")
        print(f"{'events':>8} {'page kB':>9} {'build s':>8} {'first render ms':>16} "
              f"{'timeline svg kB':>16} {'timeline s':>11}")
        worst_median = 0.0
        for n in sizes:
            r = make_run(args.relays, n)
            began = time.perf_counter()
            text = trace_page(r.trace)
            build = time.perf_counter() - began
            page = Path(tmp) / f"run{n}.html"
            write_page(page, text)
            renders = [_load(driver, page.as_uri()) for _ in range(args.repeat)]
            reference = f"{'-':>16} {'-':>11}"
            if n <= args.picture_upto:
                began = time.perf_counter()
                svg = Path(tmp) / f"run{n}.svg"
                draw_timeline(r.trace, svg)
                picture = time.perf_counter() - began
                reference = f"{svg.stat().st_size / 1e3:>16,.0f} {picture:>11.2f}"
            print(f"{len(r.trace):>8} {page.stat().st_size / 1e3:>9,.0f} {build:>8.2f} "
                  f"{statistics.median(renders):>16,.0f} {reference}", flush=True)
            if n == max(sizes):
                driver.execute_script("RSVIEW.select(Math.floor(RSVIEW.view.count() / 2))")
                steps = driver.execute_script("return RSVIEW.stepTimes(arguments[0])",
                                              args.steps)
                median, worst = statistics.median(steps), max(steps)
                worst_median = median
                ok = median < args.target and worst < args.target
                print(f"scrubbing at {len(r.trace):,} events: {median:.1f} ms per step "
                      f"(median of {len(steps)}), worst {worst:.1f} ms; target "
                      f"{args.target:g} ms: {'PASS' if ok else 'MISS'}")
                if not ok:
                    code = 1
        ratio = f" ({args.target / worst_median:.0f}x under the target)" if worst_median else ""
        print(f"scrubbing{ratio}")
    return code


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
