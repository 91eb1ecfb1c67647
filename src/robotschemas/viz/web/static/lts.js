// lts.js: the LTS page: states at the positions the layout gave them, transitions as
// SVG paths, and the path of a trace highlighted, with a scrubber along it.
"use strict";

const SVGNS = "http://www.w3.org/2000/svg";
const R = 15; // px: a state's radius

function svg(tag, attrs, text) {
  const e = document.createElementNS(SVGNS, tag);
  if (attrs) for (const k in attrs) e.setAttribute(k, attrs[k]);
  if (text !== undefined) e.textContent = text;
  return e;
}

function LtsView(data, root) {
  this.data = data;
  this.root = root;
  this.lts = data.lts;
  this.path = data.path || [];
  this.sel = 0;
  this.build();
  this.update();
}

LtsView.prototype.count = function () { return this.path.length + 1; };

// the state the selection is at: the start of the path, or the end of step sel - 1
LtsView.prototype.current = function () {
  if (!this.lts) return null;
  if (!this.path.length || this.sel === 0) return this.path.length ? this.path[0].s : this.lts.initial;
  return this.path[this.sel - 1].d;
};

LtsView.prototype.build = function () {
  const r = this.root, d = this.data;
  r.textContent = "";
  r.className = "rsview page-lts";
  const head = el("header", { id: "head" });
  const top = el("div", { class: "top" });
  top.appendChild(el("span", { class: "title" }, d.title));
  for (const f of d.facts || []) top.appendChild(el("span", { class: "fact" }, f));
  head.appendChild(top);
  for (const n of d.notes || []) head.appendChild(el("div", { class: "note" }, n));
  r.appendChild(head);
  if (!this.lts) {
    r.appendChild(el("div", { id: "message", class: "message" }, d.message || "nothing to draw"));
    return;
  }
  const bar = el("div", { id: "bar" });
  const zin = el("button", { id: "zin" }, "+"), zout = el("button", { id: "zout" }, "\u2212");
  const fit = el("button", { id: "fit" }, "fit");
  bar.append(zin, zout, fit);
  bar.appendChild(legendOf(["running", "ok", "abort"]));
  r.appendChild(bar);
  this.box = el("div", { id: "graph" });
  this.svg = svg("svg", { id: "lts", width: "100%", height: "100%" });
  const defs = svg("defs");
  for (const [id, colour] of [["arr", "#78909c"], ["arr-path", "#d81b60"]]) {
    const m = svg("marker", { id: id, viewBox: "0 0 10 10", refX: "9", refY: "5",
      markerWidth: "7", markerHeight: "7", orient: "auto-start-reverse" });
    m.appendChild(svg("path", { d: "M0,0 L10,5 L0,10 z", fill: colour }));
    defs.appendChild(m);
  }
  this.svg.appendChild(defs);
  this.world = svg("g", { id: "world" });
  this.svg.appendChild(this.world);
  this.box.appendChild(this.svg);
  r.appendChild(this.box);
  this.drawGraph();
  this.fitView();
  this.wire(zin, zout, fit);
  if (this.path.length) {
    const sc = el("div", { id: "scrub" });
    this.range = el("input", { id: "range", type: "range", min: "0", max: String(this.path.length),
      value: "0", "aria-label": "step of the path" });
    const b = (id, text) => el("button", { id: id }, text);
    this.where = el("span", { id: "where" });
    sc.append(b("first", "|<"), b("prev", "<"), this.range, b("next", ">"),
      b("last", ">|"), this.where);
    r.appendChild(sc);
    const panels = el("div", { id: "panels" });
    const s = el("section", { id: "p-steps" });
    s.appendChild(el("h3", null, "the trace's path"));
    this.stepsEl = el("ol", { id: "steps", start: "0" });
    this.path.forEach((p, k) => {
      const li = el("li", { class: "step" + (p.cycle ? " cycle" : ""), "data-k": String(k) });
      li.append(el("span", { class: "lab" }, p.label), el("span", { class: "sub" },
        p.s + " \u2192 " + p.d));
      li.onclick = () => this.select(k + 1);
      this.stepsEl.appendChild(li);
    });
    s.appendChild(this.stepsEl);
    panels.appendChild(s);
    r.appendChild(panels);
    const self = this;
    document.getElementById("first").onclick = () => self.select(0);
    document.getElementById("last").onclick = () => self.select(self.count() - 1);
    document.getElementById("prev").onclick = () => self.select(self.sel - 1);
    document.getElementById("next").onclick = () => self.select(self.sel + 1);
    this.range.addEventListener("input", () => self.select(parseInt(self.range.value, 10)));
    document.addEventListener("keydown", (ev) => {
      if (ev.key === "ArrowLeft") { ev.preventDefault(); self.select(self.sel - 1); }
      if (ev.key === "ArrowRight") { ev.preventDefault(); self.select(self.sel + 1); }
      if (ev.key === "Home") { ev.preventDefault(); self.select(0); }
      if (ev.key === "End") { ev.preventDefault(); self.select(self.count() - 1); }
    }, true);
  }
};

LtsView.prototype.drawGraph = function () {
  const L = this.lts, pos = L.states;
  const pairs = new Set(L.edges.map((e) => e.s + ">" + e.d));
  const onPath = new Map();
  for (const p of this.path) onPath.set(p.e, (onPath.get(p.e) || 0) + 1);
  const eg = svg("g", { class: "edges" }), lg = svg("g", { class: "labels" });
  this.edgeEls = [];
  L.edges.forEach((e, k) => {
    const a = pos[e.s], b = pos[e.d];
    let dpath, lx, ly;
    if (e.s === e.d) {
      dpath = "M" + (a.x - 8) + "," + (a.y - R + 2) + " C" + (a.x - 30) + "," + (a.y - 55) + " "
        + (a.x + 30) + "," + (a.y - 55) + " " + (a.x + 8) + "," + (a.y - R + 2);
      lx = a.x; ly = a.y - 48;
    } else {
      const dx = b.x - a.x, dy = b.y - a.y, len = Math.max(1, Math.hypot(dx, dy));
      const ux = dx / len, uy = dy / len;
      const bend = pairs.has(e.d + ">" + e.s) ? 22 : (Math.abs(dy) < 1 || dy < 0 ? 34 : 0);
      const mx = (a.x + b.x) / 2 - uy * bend, my = (a.y + b.y) / 2 + ux * bend;
      const sx = a.x + ux * R, sy = a.y + uy * R, tx = b.x - ux * (R + 2), ty = b.y - uy * (R + 2);
      dpath = "M" + sx + "," + sy + " Q" + mx + "," + my + " " + tx + "," + ty;
      lx = (sx + 2 * mx + tx) / 4; ly = (sy + 2 * my + ty) / 4;
    }
    const cls = "edge" + (e.tau ? " tau" : "") + (onPath.has(k) ? " on-path" : "");
    const p = svg("path", { d: dpath, class: cls, "data-e": String(k),
      "marker-end": onPath.has(k) ? "url(#arr-path)" : "url(#arr)" });
    eg.appendChild(p);
    this.edgeEls.push(p);
    const text = e.labels.length > 3 ? e.labels.slice(0, 3).join(", ") + ", \u2026"
      : e.labels.join(", ");
    const t = svg("text", { x: String(lx), y: String(ly - 3), class: "elabel" + (e.tau ? " tau" : "") }, text);
    t.appendChild(svg("title", null, e.labels.join(", ")));
    lg.appendChild(t);
  });
  const sg = svg("g", { class: "states" });
  this.stateEls = [];
  pos.forEach((st, k) => {
    const g = svg("g", { class: "state st-" + st.status + (k === L.initial ? " initial" : ""),
      "data-s": String(k), transform: "translate(" + st.x + "," + st.y + ")" });
    g.appendChild(svg("circle", { r: String(R) }));
    if (st.status !== "running") g.appendChild(svg("circle", { r: String(R - 4), class: "inner" }));
    g.appendChild(svg("text", { y: "4" }, String(k)));
    g.appendChild(svg("title", null, "state " + k + " (" + st.status + ")" + (st.desc ? ": " + st.desc : "")));
    sg.appendChild(g);
    this.stateEls.push(g);
  });
  const a = pos[L.initial];
  if (a) eg.appendChild(svg("path", { d: "M" + (a.x - 45) + "," + a.y + " L" + (a.x - R - 2) + "," + a.y,
    class: "edge start", "marker-end": "url(#arr)" }));
  this.world.append(eg, lg, sg);
};

LtsView.prototype.fitView = function () {
  const L = this.lts;
  this.vb = { x: -60, y: -70, w: Math.max(200, L.width + 120), h: Math.max(150, L.height + 130) };
  this.applyView();
};
LtsView.prototype.applyView = function () {
  const v = this.vb;
  this.svg.setAttribute("viewBox", v.x + " " + v.y + " " + v.w + " " + v.h);
};

LtsView.prototype.wire = function (zin, zout, fit) {
  const self = this;
  const zoom = (f) => {
    const v = self.vb, cx = v.x + v.w / 2, cy = v.y + v.h / 2;
    v.w *= f; v.h *= f; v.x = cx - v.w / 2; v.y = cy - v.h / 2;
    self.applyView();
  };
  zin.onclick = () => zoom(0.7);
  zout.onclick = () => zoom(1.4);
  fit.onclick = () => self.fitView();
  this.svg.addEventListener("wheel", (ev) => { ev.preventDefault(); zoom(ev.deltaY > 0 ? 1.15 : 0.87); },
    { passive: false });
  let drag = null;
  this.svg.addEventListener("mousedown", (ev) => { drag = { x: ev.clientX, y: ev.clientY }; });
  window.addEventListener("mouseup", () => { drag = null; });
  window.addEventListener("mousemove", (ev) => {
    if (!drag) return;
    const rect = self.svg.getBoundingClientRect();
    const s = self.vb.w / Math.max(1, rect.width);
    self.vb.x -= (ev.clientX - drag.x) * s;
    self.vb.y -= (ev.clientY - drag.y) * s;
    drag = { x: ev.clientX, y: ev.clientY };
    self.applyView();
  });
};

LtsView.prototype.select = function (k) {
  this.sel = Math.max(0, Math.min(this.count() - 1, k | 0));
  this.update();
};

LtsView.prototype.update = function () {
  if (!this.lts) return;
  const cur = this.current();
  this.stateEls.forEach((g, k) => g.classList.toggle("cur", k === cur));
  const edge = this.sel > 0 && this.path.length ? this.path[this.sel - 1].e : -1;
  this.edgeEls.forEach((p, k) => p.classList.toggle("cur-edge", k === edge));
  if (this.range) {
    this.range.value = String(this.sel);
    const step = this.sel > 0 ? this.path[this.sel - 1] : null;
    this.where.textContent = "step " + this.sel + " / " + this.path.length + "  \u00b7  state " + cur
      + (step ? "  \u00b7  after " + step.label : "  \u00b7  the start");
    const items = this.stepsEl.children;
    for (let k = 0; k < items.length; k++) items[k].classList.toggle("sel", k === this.sel - 1);
  }
};
