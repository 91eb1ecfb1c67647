// ui.js: the page of a run: its layout, the plan tree's rows, the scrubber, the
// keyboard and mouse, and the selection (panels.js fills the panels).
"use strict";

function el(tag, attrs, text) {
  const e = document.createElement(tag);
  if (attrs) for (const k in attrs) {
    if (k === "class") e.className = attrs[k];
    else if (k === "hidden") e.hidden = !!attrs[k];
    else e.setAttribute(k, attrs[k]);
  }
  if (text !== undefined && text !== null) e.textContent = text;
  return e;
}

// the colour key of the statuses
function legendOf(statuses) {
  const legend = el("span", { id: "legend" });
  for (const s of statuses) {
    const item = el("span", { class: "lg", "data-status": s });
    item.append(el("span", { class: "dot" }), document.createTextNode(s));
    legend.appendChild(item);
  }
  return legend;
}

function fmtNum(x) {
  if (!isFinite(x)) return String(x);
  if (Number.isInteger(x)) return String(x);
  const a = Math.abs(x);
  if (a >= 1e-3 && a < 1e6) return String(+x.toPrecision(6));
  return x.toExponential(3);
}

function fmtVal(v) {
  if (v === null || v === undefined) return "#";
  if (typeof v === "boolean") return v ? "true" : "false";
  if (typeof v === "number") return fmtNum(v);
  if (typeof v === "string") return v;
  return JSON.stringify(v);
}

// bindings as written; a shared SI records its results as __r0, __r1, ... and they are
// shown under the names the node gives them
function fmtBindings(b, node) {
  if (!b) return "";
  const names = node && node.results ? node.results : [];
  return Object.keys(b).sort().map((k) => {
    const m = /^__r(\d+)$/.exec(k);
    const shown = m && names[+m[1]] !== undefined ? names[+m[1]] : k;
    return shown + "=" + fmtVal(b[k]);
  }).join(", ");
}

function View(data, root) {
  this.data = data;
  this.root = root;
  this.model = new RunModel(data);
  this.cex = null;
  if (data.page === "cex") {
    const c = data.header.counterexample || {};
    const steps = Array.isArray(c.steps) ? c.steps : [];
    const evAt = [];
    let seen = -1;
    for (const s of steps) {
      if (s.label !== "tau" && s.label !== "tick") seen++;
      evAt.push(Math.min(seen, this.model.n - 1));
    }
    this.cex = { info: c, steps: steps, nodes: data.cex_nodes || [], evAt: evAt,
      loopStart: c.kind === "lasso" && Number.isInteger(c.loop_start) ? c.loop_start : -1 };
  }
  this.axis = "time";
  this.sel = Math.max(0, this.count() - 1);
  this.selNode = null;
  this.query = "";
  this.matches = [];
  this.matchAt = -1;
  this.rowEls = new Map();
  this.portEls = new Map();
  this.follow = true;
  this.live = !!data.live;
  this.liveDone = false;
  this.build();
  this.timeline = new Timeline(this, this.canvas);
  this.layout();
  this.timeline.fit();
  this.update();
  if (data.live) this.connect(data.live);
}

View.prototype.count = function () {
  return this.cex ? this.cex.steps.length : this.model.n;
};

// the event index that the selected position stands for
View.prototype.eventIndex = function () {
  if (!this.cex) return this.sel;
  return this.cex.evAt.length ? this.cex.evAt[this.sel] : -1;
};

View.prototype.scrollTop = function () { return this.scroll.scrollTop; };

View.prototype.build = function () {
  const r = this.root;
  r.textContent = "";
  r.className = "rsview page-" + this.data.page;
  this.head = el("header", { id: "head" });
  r.appendChild(this.head);
  const bar = el("div", { id: "bar" });
  this.search = el("input", { id: "search", type: "search", autocomplete: "off",
    placeholder: "search instances and ports (Enter: next)" });
  this.found = el("span", { id: "found" });
  bar.append(this.search, this.found);
  if (!this.cex) {
    const lab = el("label", { class: "axis" }, "x axis ");
    this.axisSel = el("select", { id: "axis" });
    this.axisSel.append(el("option", { value: "time" }, "time"),
      el("option", { value: "order" }, "event order"));
    lab.appendChild(this.axisSel);
    bar.appendChild(lab);
  }
  const zin = el("button", { id: "zin", title: "zoom in (or Ctrl + wheel)" }, "+");
  const zout = el("button", { id: "zout", title: "zoom out" }, "\u2212");
  const fit = el("button", { id: "fit", title: "show everything" }, "fit");
  bar.append(zin, zout, fit);
  bar.appendChild(legendOf(["not-started", "running", "ok", "abort", "killed", "stuck",
    "stopped"]));
  r.appendChild(bar);
  this.scroll = el("div", { id: "scroll" });
  const tree = el("div", { id: "tree" });
  tree.appendChild(el("div", { class: "axis-spacer" }, this.data.tree_note ? "places" : "plan"));
  this.rowsEl = el("div", { id: "rows" });
  tree.appendChild(this.rowsEl);
  const col = el("div", { id: "tlcol" });
  this.canvas = el("canvas", { id: "tl" });
  col.appendChild(this.canvas);
  this.scroll.append(tree, col);
  r.appendChild(this.scroll);
  const sc = el("div", { id: "scrub" });
  const b = (id, text, title) => el("button", { id: id, title: title }, text);
  this.range = el("input", { id: "range", type: "range", min: "0", max: "0", value: "0",
    "aria-label": "selected event" });
  this.where = el("span", { id: "where" });
  sc.append(b("first", "|<", "first (Home)"), b("prevt", "<<", "previous time (Shift+\u2190)"),
    b("prev", "<", "previous (\u2190)"), this.range, b("next", ">", "next (\u2192)"),
    b("nextt", ">>", "next time (Shift+\u2192)"), b("last", ">|", "last (End)"), this.where);
  r.appendChild(sc);
  const panels = el("div", { id: "panels" });
  const sec = (id, title) => {
    const s = el("section", { id: id });
    s.appendChild(el("h3", null, title));
    panels.appendChild(s);
    return s;
  };
  if (this.cex) {
    const s = sec("p-steps", "counterexample");
    this.cexInfo = el("div", { id: "cexinfo" });
    this.stepsEl = el("ol", { id: "steps", start: "0" });
    s.append(this.cexInfo, this.stepsEl);
  }
  this.eventsEl = el("div", { id: "events" });
  sec("p-events", "events").appendChild(this.eventsEl);
  const ps = sec("p-ports", "ports");
  this.portsTable = el("table", { id: "ports" });
  const head = el("thead");
  const hr = el("tr");
  hr.append(el("th", null, "port"), el("th", null, "value"), el("th", null, "since"));
  head.appendChild(hr);
  this.portsBody = el("tbody");
  this.portsTable.append(head, this.portsBody);
  ps.appendChild(this.portsTable);
  const ds = sec("p-detail", "selected");
  this.detailEl = el("div", { id: "detail" }, "click a row of the plan");
  ds.appendChild(this.detailEl);
  ds.appendChild(el("h3", null, "bindings"));
  this.bindsEl = el("div", { id: "binds" });
  ds.appendChild(this.bindsEl);
  r.appendChild(panels);
  this.wire(zin, zout, fit);
};

View.prototype.wire = function (zin, zout, fit) {
  const self = this;
  const go = (i) => { self.select(i); };
  document.getElementById("first").onclick = () => go(0);
  document.getElementById("last").onclick = () => go(self.count() - 1);
  document.getElementById("prev").onclick = () => go(self.sel - 1);
  document.getElementById("next").onclick = () => go(self.sel + 1);
  document.getElementById("prevt").onclick = () => go(self.prevTime());
  document.getElementById("nextt").onclick = () => go(self.nextTime());
  this.range.addEventListener("input", () => go(parseInt(self.range.value, 10)));
  zin.onclick = () => { self.timeline.zoom(0.5); self.draw(); };
  zout.onclick = () => { self.timeline.zoom(2); self.draw(); };
  fit.onclick = () => { self.timeline.fit(); self.draw(); };
  if (this.axisSel) this.axisSel.onchange = () => {
    self.axis = self.axisSel.value;
    self.timeline.fit();
    self.draw();
  };
  this.search.addEventListener("input", () => self.find(self.search.value));
  this.search.addEventListener("keydown", (ev) => {
    if (ev.key === "Enter") { ev.preventDefault(); self.nextMatch(ev.shiftKey ? -1 : 1); }
    if (ev.key === "Escape") { self.search.value = ""; self.find(""); }
  });
  document.addEventListener("keydown", (ev) => {
    if (ev.target === self.search || ev.altKey || ev.metaKey) return;
    const keys = { ArrowLeft: -1, ArrowRight: 1 };
    if (ev.key in keys) {
      ev.preventDefault();
      if (ev.shiftKey) go(keys[ev.key] < 0 ? self.prevTime() : self.nextTime());
      else go(self.sel + keys[ev.key]);
    } else if (ev.key === "Home") { ev.preventDefault(); go(0); }
    else if (ev.key === "End") { ev.preventDefault(); go(self.count() - 1); }
    else if (ev.key === "/" && ev.target.tagName !== "INPUT") {
      ev.preventDefault(); self.search.focus();
    }
  }, true);
  this.scroll.addEventListener("scroll", () => self.requestDraw());
  window.addEventListener("resize", () => { self.layout(); self.requestDraw(); });
  let drag = null;
  this.canvas.addEventListener("mousedown", (ev) => { drag = { x: ev.clientX, moved: false }; });
  window.addEventListener("mousemove", (ev) => {
    if (!drag) return;
    const dx = ev.clientX - drag.x;
    if (Math.abs(dx) > 2) drag.moved = true;
    if (drag.moved) { self.timeline.pan(dx); drag.x = ev.clientX; self.requestDraw(); }
  });
  window.addEventListener("mouseup", (ev) => {
    if (drag && !drag.moved && ev.target === self.canvas) self.clickCanvas(ev);
    drag = null;
  });
  this.canvas.addEventListener("wheel", (ev) => {
    if (!ev.ctrlKey && !ev.shiftKey) return;
    ev.preventDefault();
    const rect = self.canvas.getBoundingClientRect();
    self.timeline.zoom(ev.deltaY > 0 ? 1.25 : 0.8, self.timeline.unpx(ev.clientX - rect.left));
    self.requestDraw();
  }, { passive: false });
};

View.prototype.prevTime = function () {
  if (this.cex) return this.sel - 1;
  return this.model.prevTime(this.sel);
};
View.prototype.nextTime = function () {
  if (this.cex) return this.sel + 1;
  return this.model.nextTime(this.sel);
};

View.prototype.clickCanvas = function (ev) {
  const rect = this.canvas.getBoundingClientRect();
  const x = this.timeline.unpx(ev.clientX - rect.left);
  const n = this.count();
  if (!n) return;
  let i;
  if (this.cex || this.axis === "order") i = Math.round(x);
  else {
    const t = this.model.t;
    let lo = 0, hi = n - 1;
    while (lo < hi) {
      const mid = (lo + hi + 1) >> 1;
      if (t[mid] <= x) lo = mid; else hi = mid - 1;
    }
    i = lo;
  }
  const y = ev.clientY - rect.top - AXIS + this.scrollTop();
  const row = this.rows.find((r) => y >= r.y && y < r.y + r.h);
  if (row && row.node) this.selectNode(row.node, false);
  this.select(i);
};

// ------------------------------------------------------------------ tree rows
View.prototype.rowFor = function (node) {
  let row = this.rowEls.get(node.id);
  if (row) return row;
  const self = this;
  row = el("div", { class: "row kind-" + node.kind, "data-node": String(node.id),
    "data-status": "not-started", title: node.text + (node.note ? " \u2014 " + node.note : "") });
  row.appendChild(el("span", { class: "ind", style: "width:" + (node.depth * 14) + "px" }));
  const tw = el("span", { class: "tw" }, "");
  tw.onclick = (ev) => { ev.stopPropagation(); self.toggle(node); };
  row.appendChild(tw);
  row.appendChild(el("span", { class: "dot" }));
  row.appendChild(el("span", { class: "lbl" }, node.label));
  if (node.note && node.kind !== "op" && node.kind !== "net" && node.kind !== "asm") {
    row.appendChild(el("span", { class: "note" }, "\u21bb"));
  }
  row.appendChild(el("span", { class: "where" }, ""));
  row.onclick = () => self.selectNode(node, true);
  this.rowEls.set(node.id, row);
  return row;
};

View.prototype.toggle = function (node) {
  node.collapsed = !node.collapsed;
  this.layout();
  this.draw();
};

View.prototype.layout = function () {
  const rows = [];
  let y = 0;
  const envH = rowHeight(null);
  if (!this.envRow) {
    this.envRow = el("div", { class: "row env", "data-node": "env",
      title: "the environment: top-level inputs written and outputs read" });
    this.envRow.append(el("span", { class: "tw" }), el("span", { class: "lbl" }, "environment"));
  }
  const order = [this.envRow];
  rows.push({ key: "env", node: null, y: y, h: envH, stripe: false });
  this.envRow.style.height = envH + "px";
  y += envH;
  let stripe = true;
  const visit = (n) => {
    const row = this.rowFor(n);
    const h = rowHeight(n);
    row.style.height = h + "px";
    row.querySelector(".tw").textContent = n.children.length ? (n.collapsed ? "\u25b8" : "\u25be") : "";
    row.classList.toggle("collapsed", n.collapsed);
    if (n.where) row.querySelector(".where").textContent = "@" + n.where;
    order.push(row);
    rows.push({ key: n.id, node: n, y: y, h: h, stripe: stripe,
      match: this.matches.indexOf(n) >= 0, selected: this.selNode === n });
    stripe = !stripe;
    y += h;
    if (!n.collapsed) for (const c of n.children) visit(c);
  };
  for (const n of this.model.roots) visit(n);
  const shown = new Set(order);
  for (const row of this.rowEls.values()) if (!shown.has(row)) row.remove();
  // put the rows in order without touching the ones already in place
  let prev = null;
  for (const row of order) {
    const want = prev ? prev.nextSibling : this.rowsEl.firstChild;
    if (want !== row) this.rowsEl.insertBefore(row, want);
    prev = row;
  }
  this.rows = rows;
  this.rowsStamp = (this.rowsStamp || 0) + 1;
  this.contentH = y;
  this.canvas.style.height = this.scroll.clientHeight + "px";
  this.laidOut = this.model.nodes.length;
  this.laidLanes = this.laneCount();
};

View.prototype.laneCount = function () {
  let s = 0;
  for (const n of this.model.nodes) s += Math.min(4, n.lanes.length);
  return s;
};

// ------------------------------------------------------------------- selection
View.prototype.select = function (i) {
  const n = this.count();
  if (!n) { this.update(); return; }
  this.sel = Math.max(0, Math.min(n - 1, i | 0));
  this.follow = this.sel === n - 1;
  this.timeline.follow(this.sel);
  this.update();
};

View.prototype.selectNode = function (node, jump) {
  this.selNode = node;
  for (const r of this.rows) r.selected = r.node === node;
  this.rowsStamp++;
  for (const [id, row] of this.rowEls) row.classList.toggle("sel", id === node.id);
  if (jump && !this.cex && node.acts.length) {
    const cur = this.model.actAt(node, this.eventIndex());
    if (!cur) this.select(node.acts[0].i);
  }
  this.update();
};

View.prototype.requestDraw = function () {
  if (this.pendingDraw) return;
  this.pendingDraw = true;
  requestAnimationFrame(() => { this.pendingDraw = false; this.draw(); });
};

View.prototype.draw = function () {
  if (this.model.nodes.length !== this.laidOut || this.laneCount() !== this.laidLanes) this.layout();
  this.timeline.draw();
};

View.prototype.update = function () {
  const n = this.count();
  this.range.max = String(Math.max(0, n - 1));
  this.range.value = String(this.sel);
  const i = this.eventIndex();
  const statuses = this.cex ? new Map() : this.model.statusesAt(i);
  for (const [id, row] of this.rowEls) {
    let st = statuses.get(id) || "not-started";
    if (this.cex) st = this.cex.nodes[this.sel] === id ? "running" : "not-started";
    if (row.dataset.status !== st) row.dataset.status = st;
  }
  this.statuses = statuses;
  this.updateHeader();
  this.updateWhere(i);
  this.updateEvents(i);
  this.updatePorts(i);
  this.updateDetail(i);
  if (this.cex) this.updateSteps();
  this.draw();
};
