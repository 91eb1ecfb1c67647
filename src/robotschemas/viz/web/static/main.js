// main.js: start the page from the data embedded in it, and give the tests (and the
// benchmark) a small window onto what it shows: window.RSVIEW.
"use strict";

function rsStart() {
  const data = JSON.parse(document.getElementById("rs-data").textContent);
  const root = document.getElementById("app");
  const view = data.page === "lts" ? new LtsView(data, root) : new View(data, root);
  const api = { view: view, page: data.page };
  api.select = function (i) {
    const t0 = performance.now();
    view.select(i);
    return performance.now() - t0;
  };
  api.selected = function () { return view.sel; };
  api.state = function () {
    if (data.page === "lts") return { sel: view.sel, state: view.current(), count: view.count() };
    const m = view.model, i = view.eventIndex();
    const status = {}, ports = {}, bindings = {};
    for (const n of m.nodes) if (n.site !== null && n.site !== undefined) status[n.id] = m.statusAt(n, i);
    for (const p of m.portList) {
      const j = i < 0 ? -1 : m.portAt(p, i);
      if (j >= 0) ports[p.key] = m.fieldsOf(j).value;
    }
    for (const n of m.nodes) {
      const a = m.endedAt(n, i);
      if (a) bindings[n.id] = a.bindings || {};
    }
    return { sel: view.sel, index: i, time: i >= 0 ? m.t[i] : 0, status: status, ports: ports,
      bindings: bindings, count: view.count(), runStatus: m.runStatus, live: !!view.live,
      liveDone: !!view.liveDone };
  };
  api.lanes = function () {
    if (data.page === "lts") return [];
    return view.rows.filter((r) => r.node).map((r) => ({
      node: r.node.id, label: r.node.label, acts: r.node.acts.length,
      drawn: view.timeline.drawn.get(r.node.id) || 0, y: r.y, h: r.h,
    }));
  };
  // scroll the lanes to `top` px, draw at once, and say what was drawn
  api.drawAt = function (top) {
    view.scroll.scrollTop = top;
    view.draw();
    return { top: view.scroll.scrollTop, height: view.scroll.clientHeight, lanes: api.lanes() };
  };
  // the time of each of `count` steps forward from the current selection, each
  // including the style and layout work it causes (the benchmark's measure)
  api.stepTimes = function (count) {
    const out = [];
    for (let k = 0; k < count; k++) {
      const t0 = performance.now();
      view.select(view.sel + 1);
      void document.body.offsetHeight;
      out.push(performance.now() - t0);
    }
    return out;
  };
  api.firstRender = performance.now();
  api.ready = true;
  window.RSVIEW = api;
}

function rsSafeStart() {
  try {
    rsStart();
  } catch (e) {
    const box = document.getElementById("app");
    if (box) box.textContent = "The page could not start: " + e;
    throw e;
  }
}

if (document.readyState === "loading") document.addEventListener("DOMContentLoaded", rsSafeStart);
else rsSafeStart();
