"""The pages in a real browser: headless Chromium driven by Selenium.

Every test is bounded in time (an alarm, besides the driver's own timeouts) and the
browser is quit at the end of the module.  Without Debian's chromium and
chromium-driver (``make setup`` installs them) the tests are skipped, with the reason.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from robotschemas.kernel import run
from robotschemas.kernel.demo import EXAMPLES
from robotschemas.loader import parse_text, resolve_target
from robotschemas.strategies import closed_terms
from robotschemas.syntax.interface import term_interface
from robotschemas.syntax.printer import format_term
from robotschemas.viz.web.browser import browser_missing, chromium
from robotschemas.viz.web.data import PlanSource
from robotschemas.viz.web.page import trace_page, write_page
from robotschemas.viz.web.state import state_at
from robotschemas.viz.web.tree import plan_tree

from .helpers import ROBOTS, counterexample, example_run, example_tree, lasso

pytestmark = pytest.mark.skipif(browser_missing() is not None,
                                reason=f"headless chromium: {browser_missing()}")

COLOURS = {"running": "rgb(30, 136, 229)", "ok": "rgb(67, 160, 71)",
           "abort": "rgb(229, 57, 53)", "killed": "rgb(251, 140, 0)",
           "stuck": "rgb(142, 36, 170)", "stopped": "rgb(120, 144, 156)",
           "not-started": "rgb(207, 216, 220)"}


@pytest.fixture(scope="module")
def driver() -> Iterator[Any]:
    with chromium(1400, 900, logs=True, timeout=60) as d:
        d.get("about:blank")  # away from the new-tab page and its chrome:// resources
        time.sleep(0.5)
        d.get_log("performance")
        yield d


@pytest.fixture(autouse=True)
def time_bound() -> Iterator[None]:
    def stop(signum: int, frame: Any) -> None:
        raise TimeoutError("the browser test took more than 120 s")

    old = signal.signal(signal.SIGALRM, stop)
    signal.alarm(120)
    try:
        yield
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)


def open_page(driver: Any, url: str) -> None:
    from selenium.webdriver.support.ui import WebDriverWait

    driver.get_log("browser")  # drop what earlier pages logged
    driver.get_log("performance")
    driver.get(url)
    WebDriverWait(driver, 30).until(lambda d: d.execute_script(
        "return !!(window.RSVIEW && window.RSVIEW.ready)"))


def console_errors(driver: Any) -> list[dict[str, Any]]:
    return [e for e in driver.get_log("browser") if e["level"] in ("SEVERE", "WARNING")]


def requests(driver: Any) -> list[str]:
    urls = []
    for entry in driver.get_log("performance"):
        message = json.loads(entry["message"])["message"]
        if message["method"] == "Network.requestWillBeSent":
            urls.append(message["params"]["request"]["url"])
    return urls


def example_page(name: str, folder: Path) -> Path:
    ex, r = example_run(name)
    path = folder / f"{name}.html"
    write_page(path, trace_page(r.trace, program=str(ROBOTS / ex.plan)))
    return path


def rows(driver: Any) -> dict[str, dict[str, str]]:
    """The tree's rows: node id -> status, label, dot colour, classes."""
    return driver.execute_script("""
        const out = {};
        for (const r of document.querySelectorAll('#rows .row[data-node]')) {
          const dot = r.querySelector('.dot');
          out[r.dataset.node] = {status: r.dataset.status,
            label: r.querySelector('.lbl').textContent,
            colour: dot ? getComputedStyle(dot).backgroundColor : '', cls: r.className};
        }
        return out;""")


def ports(driver: Any) -> dict[str, Any]:
    cells = driver.execute_script("""
        const out = {};
        for (const r of document.querySelectorAll('#ports tr[data-port]')) {
          const v = r.querySelector('.pv');
          out[r.dataset.port] = [v.dataset.value, v.textContent];
        }
        return out;""")
    return {k: json.loads(v) for k, (v, _) in cells.items() if v != ""}


def text(driver: Any, element_id: str) -> str | None:
    """The text of an element, read at once (the live page rebuilds its header)."""
    return driver.execute_script(  # type: ignore[no-any-return]
        "const e = document.getElementById(arguments[0]); return e ? e.textContent : null",
        element_id)


def press(driver: Any, *keys: str) -> None:
    from selenium.webdriver.common.action_chains import ActionChains

    driver.find_element("id", "where").click()  # focus away from the search box
    ActionChains(driver).send_keys(*keys).perform()


@pytest.mark.parametrize("name", [ex.name for ex in EXAMPLES])
def test_example_pages_load_offline_without_errors(driver: Any, tmp_path: Path,
                                                   name: str) -> None:
    page = example_page(name, tmp_path)
    open_page(driver, page.as_uri())
    assert console_errors(driver) == []
    assert requests(driver) == [page.as_uri()]  # the file itself, nothing else
    _, r = example_run(name)
    nodes = example_tree(name)
    final = state_at(r.trace.events(), nodes, len(r.trace) - 1, r.status)
    shown = rows(driver)
    # scroll through the lanes; each one that comes into view is drawn
    drawn: dict[int, int] = {}
    lanes: dict[int, dict[str, Any]] = {}
    top = 0
    while True:
        frame = driver.execute_script("return RSVIEW.drawAt(arguments[0])", top)
        for lane in frame["lanes"]:
            lanes[lane["node"]] = lane
            if lane["y"] >= frame["top"] and lane["y"] + lane["h"] <= frame["top"] + \
                    frame["height"] - 28:
                drawn[lane["node"]] = lane["drawn"]
        if frame["top"] < top or top > 20_000:
            break
        top += max(40, frame["height"] - 60)
    for n in nodes:
        assert shown[str(n.id)]["label"] == n.label  # the tree shows the plan
        if n.site is not None and final.status[n.id] != "not-started":
            # a lane per instance, with a bar drawn for its activations
            assert lanes[n.id]["acts"] >= 1 and drawn[n.id] >= 1, n
    # every creation of the trace is an activation of a lane
    assert sum(lane["acts"] for lane in lanes.values()) >= len(r.trace.of_kind("create"))
    assert len(lanes) == len(nodes)  # no place outside the plan's tree
    assert driver.find_element("id", "status").text == r.status


def check_against_python(driver: Any, name: str, index: int) -> None:
    _, r = example_run(name)
    nodes = example_tree(name)
    want = state_at(r.trace.events(), nodes, index, r.status)
    assert driver.execute_script("return RSVIEW.selected()") == index
    shown = rows(driver)
    for nid, status in want.status.items():
        assert shown[str(nid)]["status"] == status, (index, nodes[nid])
        assert shown[str(nid)]["colour"] == COLOURS[status]
    assert ports(driver) == want.ports


@pytest.mark.parametrize("name", ["machine-25", "alarm", "trays-36"])
def test_the_scrubber_moves_statuses_and_port_values_as_the_trace_says(
        driver: Any, tmp_path: Path, name: str) -> None:
    from selenium.webdriver.common.keys import Keys

    open_page(driver, example_page(name, tmp_path).as_uri())
    _, r = example_run(name)
    last = len(r.trace) - 1
    check_against_python(driver, name, last)  # the page opens at the end
    press(driver, Keys.HOME)
    check_against_python(driver, name, 0)
    for _ in range(3):
        press(driver, Keys.ARROW_RIGHT)
    check_against_python(driver, name, 3)
    press(driver, Keys.ARROW_LEFT)
    check_against_python(driver, name, 2)
    driver.find_element("id", "next").click()
    check_against_python(driver, name, 3)
    # drag the range input to every creation and end of the trace
    for i, e in enumerate(r.trace.events()):
        if e["kind"] in ("create", "end", "read", "input"):
            driver.execute_script(
                "const r = document.getElementById('range'); r.value = arguments[0];"
                "r.dispatchEvent(new Event('input'));", i)
            check_against_python(driver, name, i)
    assert console_errors(driver) == []


def test_search_finds_an_instance_and_a_port(driver: Any, tmp_path: Path) -> None:
    open_page(driver, example_page("machine-25", tmp_path).as_uri())
    box = driver.find_element("id", "search")
    box.send_keys("light")
    shown = rows(driver)
    matched = [v["label"] for v in shown.values() if "match" in v["cls"].split()]
    assert matched == ["Light"]
    assert [v["label"] for v in shown.values() if "sel" in v["cls"].split()] == ["Light"]
    assert driver.find_element("id", "found").text == "1 instance(s) · 1 of 1: Light"
    assert driver.find_element("id", "detail").text.startswith("Light")
    box.clear()
    box.send_keys("press")
    shown = rows(driver)
    # Button's port is press: both Button places match, and so does its port row
    assert sorted(v["label"] for v in shown.values() if "match" in v["cls"].split()) == [
        "Button<t>", "Button<t>"]
    visible = driver.execute_script(
        "return [...document.querySelectorAll('#ports tr[data-port]')].filter(r => !r.hidden)"
        ".map(r => r.dataset.port)")
    button = next(n for n in example_tree("machine-25") if n.label == "Button<t>")
    assert sorted(visible) == ["in.press", f"n{button.id}.press"]
    assert console_errors(driver) == []


CLOSED = ROBOTS.parent / "closed.rs"


def test_a_counterexample_shows_its_steps_and_marks_the_cycle(driver: Any,
                                                              tmp_path: Path) -> None:
    from selenium.webdriver.common.keys import Keys

    labels, start = lasso(CLOSED.read_text(), "Alarm37")
    subterms = ["Button", "DELAY[2]", "Ringer", "OUT[ring, 1]", "DELAY[1]"]
    trace = counterexample(CLOSED, "Alarm37", "always eventually ring!1", labels, start,
                           subterms)
    src = tmp_path / "cex.json"
    trace.save(src)
    page = tmp_path / "cex.html"
    write_page(page, trace_page(trace, trace_path=str(src)))
    open_page(driver, page.as_uri())
    assert console_errors(driver) == [] and requests(driver) == [page.as_uri()]
    steps = driver.find_elements("css selector", "#steps li.step")
    assert len(steps) == len(labels)
    cycle = [int(li.get_attribute("data-k")) for li in
             driver.find_elements("css selector", "#steps li.cycle")]
    assert cycle == list(range(start, len(labels)))
    (first,) = driver.find_elements("css selector", "#steps li.loop-start")
    assert int(first.get_attribute("data-k")) == start
    head = driver.find_element("id", "cex-head").text
    assert head.startswith("counterexample to always eventually ring!1 · lasso")
    assert f"the cycle from step {start}" in head
    # the step's subterm is lit in the tree as the scrubber goes
    press(driver, Keys.HOME)
    for k in range(min(5, len(labels))):
        shown = rows(driver)
        lit = [v["label"] for v in shown.values() if v["status"] == "running"]
        assert lit == [subterms[k % len(subterms)]], k
        assert "sel" in steps[k].get_attribute("class").split()
        press(driver, Keys.ARROW_RIGHT)


def test_the_lts_page_draws_the_path_of_a_trace(driver: Any, tmp_path: Path) -> None:
    from selenium.webdriver.common.keys import Keys

    from robotschemas.cli.main import main

    trace, page = tmp_path / "r.json", tmp_path / "l.html"
    assert main(["run", str(CLOSED), "Relay15", "--input", "p=1@1", "--trace",
                 str(trace)]) == 0
    assert main(["view", str(CLOSED), "Relay15", "--lts", "--trace", str(trace), "-o",
                 str(page)]) == 0
    data = json.loads(page.read_text().split('id="rs-data">')[1].split("</script>")[0])
    open_page(driver, page.as_uri())
    assert console_errors(driver) == [] and requests(driver) == [page.as_uri()]
    assert len(driver.find_elements("css selector", "#lts g.state")) == 18
    on_path = {int(p.get_attribute("data-e")) for p in
               driver.find_elements("css selector", "#lts path.on-path")}
    assert on_path == {p["e"] for p in data["path"]}

    def current() -> int:
        (g,) = driver.find_elements("css selector", "#lts g.state.cur")
        return int(g.get_attribute("data-s"))

    assert current() == data["lts"]["initial"]
    for step in data["path"]:
        press(driver, Keys.ARROW_RIGHT)
        assert current() == step["d"]
    press(driver, Keys.HOME)
    assert current() == data["lts"]["initial"]


def test_a_realtime_run_is_shown_live(driver: Any, tmp_path: Path) -> None:
    from selenium.webdriver.support.ui import WebDriverWait

    plan = tmp_path / "p.rs"
    steps = " ; ".join(f"DELAY[1] ; OUT[b, {k % 2}]" for k in range(8))
    plan.write_text(f"port b\nSlow = {steps}\n")
    rs = Path(sys.executable).with_name("rs")
    proc = subprocess.Popen([str(rs), "run", str(plan), "Slow", "--realtime", "--time-scale",
                             "0.4", "--serve", "--serve-for", "30"], stderr=subprocess.PIPE,
                            stdout=subprocess.DEVNULL, text=True,
                            env=dict(os.environ, PYTHONUNBUFFERED="1"))
    try:
        assert proc.stderr is not None
        url = proc.stderr.readline().split(" at ")[1].split(" ")[0]
        open_page(driver, url)
        seen = []
        state = driver.execute_script("return RSVIEW.state()")
        assert state["live"] and not state["liveDone"]
        assert text(driver, "live") == "live" and text(driver, "status") == "running"
        while not state["liveDone"]:
            seen.append(state["count"])
            time.sleep(0.2)
            state = driver.execute_script("return RSVIEW.state()")
        assert len(set(seen)) >= 3  # events arrived while it ran
        WebDriverWait(driver, 10).until(lambda d: text(d, "status") == "ok")
        assert text(driver, "live") == "live run ended"
        assert state["runStatus"] == "ok" and state["ports"]["out.b"] == 1
        assert console_errors(driver) == []
        assert {u.split("/")[2] for u in requests(driver)} == {url.split("/")[2]}
    finally:
        proc.kill()
        proc.wait(10)


_OPS = st.sampled_from([";", ":", "#", "##", ","])


@settings(max_examples=10, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(closed_terms(4), closed_terms(4), _OPS, st.integers(0, 3))
def test_the_page_and_python_agree_on_generated_runs(driver: Any, tmp_path: Path,
                                                     p: Any, q: Any, op: str,
                                                     seed: int) -> None:
    body = f"({format_term(p)}, Q)" if op == "," else f"({format_term(p)}) {op} Q"
    src = f"port a, b, x, y\nQ = {format_term(q)}\nT = {body}"
    model, term = resolve_target(parse_text(src), "T", None, results=True)
    ins = term_interface(term, model).ins
    r = run(src, "T", inputs=[i for i in ("a=1@0", "b=0@1", "a=0@2") if i[0] in ins],
            seed=seed, until=5, max_events=5_000, max_instant_steps=5_000)
    nodes = plan_tree(model, term, r.trace.sites)
    page = tmp_path / "gen.html"
    write_page(page, trace_page(r.trace, source=PlanSource("<gen>", None,
                                                           program=parse_text(src))))
    open_page(driver, page.as_uri())
    # the page has the tree Python has
    assert driver.execute_script("return RSVIEW.view.data.tree") == [
        n.to_json() | {"results": list(n.results)} for n in nodes]
    events = r.trace.events()
    for i in range(len(events)):
        got = driver.execute_script("RSVIEW.select(arguments[0]); return RSVIEW.state()", i)
        want = state_at(events, nodes, i, r.status)
        assert {int(k): v for k, v in got["status"].items() if int(k) < len(nodes)} == \
            want.status, (src, i)
        assert got["ports"] == want.ports, (src, i)
        assert {int(k): v for k, v in got["bindings"].items()} == want.bindings, (src, i)
    assert console_errors(driver) == []


def test_collapsing_a_composite_hides_its_lanes(driver: Any, tmp_path: Path) -> None:
    open_page(driver, example_page("servo", tmp_path).as_uri())
    nodes = example_tree("servo")
    joint = next(n for n in nodes if n.label == "Joint[1]")
    inside = {n.id for n in nodes if n.up == joint.id}
    lanes = {lane["node"] for lane in driver.execute_script("return RSVIEW.lanes()")}
    assert inside <= lanes
    driver.find_element("css selector", f'.row[data-node="{joint.id}"] .tw').click()
    lanes = {lane["node"] for lane in driver.execute_script("return RSVIEW.lanes()")}
    assert joint.id in lanes and not inside & lanes
    assert set(rows(driver)) == {str(i) for i in lanes} | {"env"}
    driver.find_element("css selector", f'.row[data-node="{joint.id}"] .tw').click()
    assert inside <= {lane["node"] for lane in driver.execute_script("return RSVIEW.lanes()")}


def test_errors_show_in_the_header_with_their_traceback(driver: Any, tmp_path: Path) -> None:
    (tmp_path / "p.rs").write_text("schema Boom\nT = Boom ; DELAY[1]\n")
    (tmp_path / "p.py").write_text(
        "from robotschemas.kernel import schema\n\n@schema\nasync def Boom(ctx):\n"
        "    raise ValueError('the gripper is jammed')\n")
    from robotschemas.cli.main import main

    page = tmp_path / "p.html"
    assert main(["run", str(tmp_path / "p.rs"), "T", "--schemas", str(tmp_path / "p.py"),
                 "--html", str(page)]) == 0
    open_page(driver, page.as_uri())
    (summary,) = driver.find_elements("css selector", "#errors details.error summary")
    assert summary.text == ("error in Boom #2 at t=0: ValueError: the gripper is jammed")
    trace_text = driver.execute_script(
        "return document.querySelector('#errors details.error pre').textContent")
    assert "Traceback" in trace_text and "raise ValueError('the gripper is jammed')" in \
        trace_text
    boom = next(v for v in rows(driver).values() if v["label"] == "Boom")
    assert boom["status"] == "abort"
    assert console_errors(driver) == []


def test_a_distributed_runs_nodes_show_and_can_be_searched(driver: Any,
                                                          tmp_path: Path) -> None:
    from robotschemas.kernel import Trace

    ex, r = example_run("machine-25")
    events = [dict(e, node="arm" if e.get("name") == "Light" else "cell")
              for e in r.trace.events()]
    trace = Trace(r.trace.header, events=events)
    page = tmp_path / "d.html"
    write_page(page, trace_page(trace, program=str(ROBOTS / ex.plan)))
    open_page(driver, page.as_uri())
    where = driver.execute_script(
        "return Object.fromEntries([...document.querySelectorAll('#rows .row[data-node]')]"
        ".map(r => [r.querySelector('.lbl').textContent, r.querySelector('.where') ? "
        "r.querySelector('.where').textContent : '']))")
    assert where["Light"] == "@arm" and where["Button<t>"] == "@cell"
    driver.find_element("id", "search").send_keys("arm")
    assert [v["label"] for v in rows(driver).values() if "match" in v["cls"].split()] == [
        "Light"]
    assert console_errors(driver) == []
