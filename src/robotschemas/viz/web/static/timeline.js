// timeline.js: the swimlanes on one canvas.  Only what is on screen is drawn: the rows
// in the scrolled window, and in each row the bars and marks in the visible span,
// found by binary search and thinned to one per pixel column.
"use strict";

const COLOURS = {
  "running": "#1e88e5", "ok": "#43a047", "abort": "#e53935", "killed": "#fb8c00",
  "stuck": "#8e24aa", "stopped": "#78909c", "not-started": "#cfd8dc", "done": "#b0bec5",
};
const AXIS = 28;     // px: the time axis at the top of the canvas
const LANE = 12;     // px: one lane of a row (up to four per row)
const PAD = 8;       // px: a row's padding
const MARGIN_L = 10;
const MARGIN_R = 14;

function rowHeight(node) {
  if (!node) return PAD + LANE + 4;
  const lanes = Math.max(1, Math.min(node.lanes.length, 4));
  return PAD + LANE * lanes;
}

function actColour(act, runStatus) {
  if (act.e < 0) return COLOURS.running;
  return COLOURS[endStatus(act.status, act.cause, runStatus)] || COLOURS.done;
}

// shapes gathered per style and drawn with one fill (or stroke) each: thousands of
// bars and marks cost a few canvas calls
function Batch() { this.fills = new Map(); this.strokes = new Map(); }
Batch.prototype.fill = function (style) {
  let p = this.fills.get(style);
  if (!p) { p = new Path2D(); this.fills.set(style, p); }
  return p;
};
Batch.prototype.stroke = function (style, width) {
  const key = style + "|" + width;
  let p = this.strokes.get(key);
  if (!p) { p = new Path2D(); this.strokes.set(key, p); }
  return p;
};
Batch.prototype.flush = function (ctx) {
  for (const [style, p] of this.fills) { ctx.fillStyle = style; ctx.fill(p); }
  for (const [key, p] of this.strokes) {
    const cut = key.lastIndexOf("|");
    ctx.strokeStyle = key.slice(0, cut);
    ctx.lineWidth = +key.slice(cut + 1);
    ctx.stroke(p);
  }
  ctx.lineWidth = 1;
  this.fills.clear();
  this.strokes.clear();
};

function Timeline(view, canvas) {
  this.view = view;
  this.canvas = canvas;
  this.ctx = canvas.getContext("2d");
  this.x0 = 0;
  this.x1 = 1;
  this.drawn = new Map(); // node id -> bars drawn in the last frame (for the tests)
  this.frames = 0;
  this.batch = new Batch();
}

Timeline.prototype.size = function () {
  const dpr = window.devicePixelRatio || 1;
  const w = Math.max(50, this.canvas.clientWidth), h = Math.max(50, this.canvas.clientHeight);
  if (this.canvas.width !== Math.round(w * dpr) || this.canvas.height !== Math.round(h * dpr)) {
    this.canvas.width = Math.round(w * dpr);
    this.canvas.height = Math.round(h * dpr);
  }
  this.ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  this.w = w;
  this.h = h;
};

Timeline.prototype.px = function (x) {
  return MARGIN_L + (x - this.x0) / (this.x1 - this.x0) * (this.w - MARGIN_L - MARGIN_R);
};
Timeline.prototype.unpx = function (p) {
  return this.x0 + (p - MARGIN_L) / (this.w - MARGIN_L - MARGIN_R) * (this.x1 - this.x0);
};

// the domain of the x axis: time, or the order of events (steps of a counterexample)
Timeline.prototype.extent = function () {
  const v = this.view;
  if (v.cex) return [-0.5, Math.max(0.5, v.cex.steps.length - 0.5)];
  if (v.axis === "order") return [0, Math.max(1, v.model.n - 1)];
  return [0, Math.max(v.model.endTime, 1e-9) || 1];
};

Timeline.prototype.fit = function () {
  const e = this.extent();
  const pad = (e[1] - e[0]) * 0.01;
  this.x0 = e[0] - (this.view.cex ? 0 : pad);
  this.x1 = e[1] + pad;
};

Timeline.prototype.zoom = function (factor, centre) {
  const c = centre === undefined ? (this.x0 + this.x1) / 2 : centre;
  const e = this.extent();
  const full = (e[1] - e[0]) * 1.1;
  let span = (this.x1 - this.x0) * factor;
  span = Math.min(full, Math.max(span, this.view.cex ? 3 : 1e-6));
  const r = (c - this.x0) / (this.x1 - this.x0);
  this.x0 = c - r * span;
  this.x1 = this.x0 + span;
};

Timeline.prototype.pan = function (dx) {
  const d = dx / (this.w - MARGIN_L - MARGIN_R) * (this.x1 - this.x0);
  this.x0 -= d;
  this.x1 -= d;
};

// the x of event (or step) i
Timeline.prototype.X = function (i) {
  const v = this.view;
  if (v.cex || v.axis === "order") return i;
  return v.model.t[i];
};

// keep the selection on screen
Timeline.prototype.follow = function (i) {
  const x = this.X(i);
  if (x >= this.x0 && x <= this.x1) return;
  const span = this.x1 - this.x0;
  this.x0 = x - span * 0.8;
  this.x1 = this.x0 + span;
};

// the first index j in [from, n) whose X(get(j)) >= x (X(get(j)) ascends with j)
Timeline.prototype.firstFrom = function (n, get, x, from) {
  let lo = from || 0, hi = n;
  while (lo < hi) {
    const mid = (lo + hi) >> 1;
    if (this.X(get(mid)) < x) lo = mid + 1; else hi = mid;
  }
  return lo;
};

// The picture is two layers: the lanes (bars, marks, arrows, ticks), drawn only when
// the view, the data or the rows change, and kept in an offscreen canvas; and the
// selection (the cursor and the shade over what comes after it) with the axis, drawn
// over a copy of it each time.  Moving the selection redraws only the second.
Timeline.prototype.draw = function () {
  this.size();
  const v = this.view;
  const key = [this.x0, this.x1, v.scrollTop(), this.w, this.h, this.canvas.width,
    v.model.version, v.rowsStamp, v.axis].join("|");
  if (!this.layer || this.layerKey !== key) {
    if (!this.layer) this.layer = document.createElement("canvas");
    this.layer.width = this.canvas.width;
    this.layer.height = this.canvas.height;
    const own = this.ctx;
    this.ctx = this.layer.getContext("2d");
    this.ctx.setTransform(own.getTransform());
    try { this.drawLanes(); } finally { this.ctx = own; }
    this.layerKey = key;
    this.frames++;
  }
  const ctx = this.ctx;
  ctx.save();
  ctx.setTransform(1, 0, 0, 1, 0, 0);
  ctx.clearRect(0, 0, this.canvas.width, this.canvas.height);
  ctx.drawImage(this.layer, 0, 0);
  ctx.restore();
  ctx.font = "11px system-ui, sans-serif";
  this.drawFuture();
  this.drawAxis();
};

Timeline.prototype.drawLanes = function () {
  const ctx = this.ctx, v = this.view;
  ctx.clearRect(0, 0, this.w, this.h);
  ctx.font = "11px system-ui, sans-serif";
  const top = v.scrollTop();
  const rows = v.rows;
  this.drawn = new Map();
  this.rowY = new Map();
  for (const r of rows) this.rowY.set(r.key, r);
  const bottom = top + this.h - AXIS;
  this.drawTicks(top);
  for (const r of rows) {
    if (r.y + r.h < top || r.y > bottom) continue;
    const y = AXIS + r.y - top;
    if (r.stripe) { ctx.fillStyle = "#f7f9fb"; ctx.fillRect(0, y, this.w, r.h); }
    if (r.match) { ctx.fillStyle = "rgba(255, 214, 0, 0.18)"; ctx.fillRect(0, y, this.w, r.h); }
    if (r.selected) { ctx.fillStyle = "rgba(30, 136, 229, 0.08)"; ctx.fillRect(0, y, this.w, r.h); }
    if (v.cex) this.drawCexRow(r, y);
    else this.drawRow(r, y);
  }
  this.batch.flush(ctx);
  if (v.cex) this.drawCycle(top);
  else this.drawArrows(top, bottom);
  this.batch.flush(ctx);
};

Timeline.prototype.drawTicks = function (top) {
  const ctx = this.ctx, v = this.view, m = v.model;
  if (v.cex) return;
  ctx.strokeStyle = "#e3e8ee";
  ctx.lineWidth = 1;
  ctx.beginPath();
  if (v.axis === "time") {
    const first = Math.max(1, Math.ceil(this.x0)), last = Math.min(Math.floor(this.x1),
      Math.floor(m.endTime + 1e-9));
    const every = Math.max(1, Math.ceil((last - first + 1) * 4 / Math.max(1, this.w)));
    for (let k = first; k <= last; k += every) {
      const p = Math.round(this.px(k)) + 0.5;
      ctx.moveTo(p, AXIS);
      ctx.lineTo(p, this.h);
    }
  } else {
    // a tick between two events whose times are in different units; at most one line
    // every 3 px (then a jump by binary search)
    const tc = m.timeChanges, get = (j) => tc[j];
    let j = this.firstFrom(tc.length, get, this.x0, 0);
    while (j < tc.length) {
      const i = tc[j];
      if (i > this.x1) break;
      if (Math.floor(m.t[i] + 1e-9) <= Math.floor(m.t[i - 1] + 1e-9)) { j++; continue; }
      const p = Math.round(this.px(i - 0.5)) + 0.5;
      ctx.moveTo(p, AXIS);
      ctx.lineTo(p, this.h);
      j = this.firstFrom(tc.length, get, this.unpx(p + 3), j + 1);
    }
  }
  ctx.stroke();
};

Timeline.prototype.drawRow = function (r, y) {
  const ctx = this.ctx, v = this.view, m = v.model;
  const node = r.node;
  if (!node) { this.drawEnvRow(y, r.h); return; }
  let bars = 0;
  const endX = m.n > 0 ? this.X(m.n - 1) : 0;
  if (node.lanes.length === 0 && node.span) {
    const a = this.px(this.X(node.span[0])), b = this.px(this.X(node.span[1]));
    ctx.fillStyle = "#b0bec5";
    ctx.fillRect(a, y + r.h / 2 - 1, Math.max(1, b - a), 2);
  }
  for (let lane = 0; lane < node.lanes.length; lane++) {
    const acts = node.lanes[lane];
    const ly = y + 4 + Math.min(lane, 3) * LANE;
    // acts of one lane do not overlap, so their ends ascend as their starts do: after a
    // bar, jump to the first act that ends in a later pixel column (at most one bar
    // per column, however many acts it holds)
    const endOf = (j) => { const a = acts[j]; return a.e >= 0 ? this.X(a.e) : endX; };
    let j = this.firstEnd(acts.length, endOf, this.x0, 0);
    while (j < acts.length) {
      const a = acts[j];
      const s = this.X(a.i);
      if (s > this.x1) break;
      const e = endOf(j);
      const p0 = this.px(s), p1 = this.px(e);
      const wpx = Math.max(2, p1 - p0);
      this.batch.fill(actColour(a, m.runStatus)).rect(p0, ly, wpx, LANE - 3);
      if (a.error >= 0) this.batch.fill("#8e0000").rect(p0, ly + LANE - 5, wpx, 2);
      bars++;
      j = this.firstEnd(acts.length, endOf, this.unpx(Math.floor(p0 + wpx) + 1), j + 1);
    }
  }
  this.drawMarks(node.marks, y, r.h);
  this.drawn.set(node.id, bars);
};

// the first j in [from, n) with end(j) >= x (end ascending)
Timeline.prototype.firstEnd = function (n, end, x, from) {
  let lo = from, hi = n;
  while (lo < hi) {
    const mid = (lo + hi) >> 1;
    if (end(mid) < x) lo = mid + 1; else hi = mid;
  }
  return lo;
};

// marks in view, at most a few per pixel column: after the ones of a column, jump to
// the next column by binary search
Timeline.prototype.drawMarks = function (marks, y, h) {
  const ctx = this.ctx, m = this.view.model;
  const get = (j) => marks[j];
  let j = this.firstFrom(marks.length, get, this.x0, 0);
  const mid = y + h / 2;
  while (j < marks.length) {
    const first = marks[j];
    const x = this.X(first);
    if (x > this.x1) break;
    const p = Math.round(this.px(x));
    const kinds = new Set();
    let k = j;
    for (; k < marks.length && k < j + 8; k++) {
      const i = marks[k];
      if (Math.round(this.px(this.X(i))) !== p) break;
      const kind = m.kind[i];
      if (kinds.has(kind)) continue;
      kinds.add(kind);
      this.mark(m.kinds[kind], p, mid);
    }
    j = this.firstFrom(marks.length, get, this.unpx(p + 0.5), k);
  }
};

Timeline.prototype.mark = function (name, p, mid) {
  const b = this.batch;
  if (name === "write" || name === "input") {
    const path = b.fill("#263238");
    path.moveTo(p - 3, mid + 1); path.lineTo(p + 3, mid + 1); path.lineTo(p, mid - 5);
    path.closePath();
  } else if (name === "read" || name === "output") {
    const path = b.fill("#546e7a");
    path.moveTo(p - 3, mid - 1); path.lineTo(p + 3, mid - 1); path.lineTo(p, mid + 5);
    path.closePath();
  } else if (name === "kill" || name === "error") {
    const path = b.stroke(name === "kill" ? "#e65100" : "#b71c1c", 2);
    path.moveTo(p - 4, mid - 4); path.lineTo(p + 4, mid + 4);
    path.moveTo(p + 4, mid - 4); path.lineTo(p - 4, mid + 4);
  } else {
    const path = b.fill("#90a4ae");
    path.moveTo(p + 2.5, mid); path.arc(p, mid, 2.5, 0, 6.3);
  }
};

Timeline.prototype.drawEnvRow = function (y, h) {
  this.drawMarks(this.view.model.envMarks, y, h);
};

// the row a node is drawn in: its own, or that of its nearest shown ancestor
Timeline.prototype.rowOf = function (node) {
  const v = this.view;
  for (let n = node; n; n = n.parent === null ? null : v.model.nodes[n.parent]) {
    const r = this.rowY.get(n.id);
    if (r) return r;
  }
  return this.rowY.get("env");
};

// arrows in view: in each column of ARROW_COL px at most one per pair of rows, then a
// jump to the next column by binary search
const ARROW_COL = 4;
Timeline.prototype.drawArrows = function (top, bottom) {
  const ctx = this.ctx, m = this.view.model, arrows = m.arrows;
  if (!arrows.length) return;
  const get = (j) => arrows[j].b;
  let j = this.firstFrom(arrows.length, get, this.x0, 0);
  const line = this.batch.stroke("rgba(38, 50, 56, 0.55)", 1);
  const head = this.batch.fill("rgba(38, 50, 56, 0.7)");
  let drawn = 0;
  const env = this.rowY.get("env");
  while (j < arrows.length) {
    const xb = this.X(arrows[j].b);
    if (xb > this.x1) break;
    const col = Math.round(this.px(xb) / ARROW_COL) * ARROW_COL;
    const pairs = new Set();
    let k = j;
    for (; k < arrows.length && k < j + 16; k++) {
      const a = arrows[k];
      const p1 = this.px(this.X(a.b));
      if (Math.round(p1 / ARROW_COL) * ARROW_COL !== col) break;
      const r0 = a.from === ENV ? env : this.rowOf(a.from);
      const r1 = a.to === ENV ? env : this.rowOf(a.to);
      if (!r0 || !r1 || r0 === r1) continue;
      if ((r0.y + r0.h < top && r1.y + r1.h < top) || (r0.y > bottom && r1.y > bottom)) continue;
      const pair = r0.key + ">" + r1.key;
      if (pairs.has(pair)) continue;
      pairs.add(pair);
      const p0 = this.px(this.X(a.a));
      const y0 = AXIS + r0.y - top + r0.h / 2, y1 = AXIS + r1.y - top + r1.h / 2;
      line.moveTo(p0, y0);
      line.bezierCurveTo(p0 + 10, y0, p1 - 10, y1, p1, y1);
      const dir = y1 > y0 ? -1 : 1;
      head.moveTo(p1, y1); head.lineTo(p1 - 3, y1 + dir * 6); head.lineTo(p1 + 3, y1 + dir * 6);
      head.closePath();
      drawn++;
    }
    j = this.firstFrom(arrows.length, get, this.unpx(col + ARROW_COL / 2), k);
  }
  this.arrowsDrawn = drawn;
};

Timeline.prototype.drawCexRow = function (r, y) {
  const ctx = this.ctx, cex = this.view.cex;
  const mid = y + r.h / 2;
  const k0 = Math.max(0, Math.ceil(this.x0)), k1 = Math.min(cex.steps.length - 1,
    Math.floor(this.x1));
  const wide = this.px(1) - this.px(0) > 46;
  let marks = 0;
  for (let k = k0; k <= k1; k++) {
    const nid = cex.nodes[k];
    const node = nid === null || nid === undefined ? null : this.view.model.nodes[nid];
    if ((node ? this.rowOf(node) : this.rowY.get("env")) !== r) continue;
    const p = this.px(k);
    ctx.fillStyle = k >= cex.loopStart && cex.loopStart >= 0 ? "#6a1b9a" : "#1e88e5";
    ctx.beginPath(); ctx.arc(p, mid, 4, 0, 6.3); ctx.fill();
    if (wide) {
      ctx.fillStyle = "#263238";
      ctx.fillText(cex.steps[k].label, p + 6, mid + 4);
    }
    marks++;
  }
  if (r.node) this.drawn.set(r.node.id, marks);
};

Timeline.prototype.drawCycle = function (top) {
  const ctx = this.ctx, cex = this.view.cex;
  if (cex.loopStart < 0) return;
  const a = this.px(cex.loopStart - 0.5), b = this.px(cex.steps.length - 0.5);
  ctx.fillStyle = "rgba(142, 36, 170, 0.08)";
  ctx.fillRect(a, AXIS, b - a, this.h - AXIS);
  ctx.strokeStyle = "#8e24aa";
  ctx.lineWidth = 1.5;
  ctx.beginPath();
  ctx.moveTo(b - 4, AXIS + 6);
  ctx.bezierCurveTo(b - 4, AXIS + 18, a + 4, AXIS + 18, a + 4, AXIS + 6);
  ctx.stroke();
  ctx.beginPath(); ctx.moveTo(a + 4, AXIS + 4); ctx.lineTo(a + 1, AXIS + 10);
  ctx.lineTo(a + 7, AXIS + 10); ctx.fillStyle = "#8e24aa"; ctx.fill();
  ctx.fillText("cycle", (a + b) / 2 - 12, AXIS + 26);
  ctx.lineWidth = 1;
};

Timeline.prototype.drawFuture = function () {
  const ctx = this.ctx, v = this.view;
  if (v.count() === 0) return;
  const p = this.px(this.X(v.sel));
  if (p < this.w) {
    ctx.fillStyle = "rgba(255, 255, 255, 0.45)";
    ctx.fillRect(Math.max(0, p), AXIS, this.w - Math.max(0, p), this.h - AXIS);
  }
  ctx.strokeStyle = "#d81b60";
  ctx.lineWidth = 1.5;
  ctx.beginPath(); ctx.moveTo(p, AXIS - 6); ctx.lineTo(p, this.h); ctx.stroke();
  ctx.lineWidth = 1;
};

function niceStep(span, px) {
  const target = span * 80 / Math.max(80, px);
  const pow = Math.pow(10, Math.floor(Math.log10(target)));
  for (const m of [1, 2, 5, 10]) if (m * pow >= target) return m * pow;
  return 10 * pow;
}

Timeline.prototype.drawAxis = function () {
  const ctx = this.ctx, v = this.view;
  ctx.fillStyle = "#fff";
  ctx.fillRect(0, 0, this.w, AXIS);
  ctx.strokeStyle = "#90a4ae";
  ctx.beginPath(); ctx.moveTo(0, AXIS - 0.5); ctx.lineTo(this.w, AXIS - 0.5); ctx.stroke();
  const step = Math.max(v.cex || v.axis === "order" ? 1 : 1e-9, niceStep(this.x1 - this.x0, this.w));
  ctx.fillStyle = "#455a64";
  ctx.beginPath();
  for (let x = Math.ceil(this.x0 / step) * step; x <= this.x1; x += step) {
    const p = Math.round(this.px(x)) + 0.5;
    ctx.moveTo(p, AXIS - 6);
    ctx.lineTo(p, AXIS);
    const text = v.cex ? "step " + Math.round(x) : v.axis === "order" ? "#" + Math.round(x)
      : fmtNum(x);
    ctx.fillText(text, p + 2, AXIS - 9);
  }
  ctx.stroke();
  ctx.fillStyle = "#90a4ae";
  ctx.fillText(v.cex ? "steps" : v.axis === "order" ? "events (in order)" : "time (units)",
    this.w - 110, 11);
};
