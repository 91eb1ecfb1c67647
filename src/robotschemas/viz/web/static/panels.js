// panels.js: what the page shows beside the timeline at the selected moment: the
// position line, the events around it, the ports, the selected node and the bindings,
// the header, the search, a counterexample's steps, and the live connection.
"use strict";

View.prototype.updateWhere = function (i) {
  const m = this.model;
  if (this.cex) {
    const s = this.cex.steps[this.sel];
    this.where.textContent = s ? "step " + this.sel + " / " + (this.count() - 1) + "  \u00b7  t = "
      + fmtNum(s.t) + "  \u00b7  " + s.label + (s.subterm ? "  by  " + s.subterm : "") : "no steps";
    return;
  }
  if (i < 0 || i >= m.n) { this.where.textContent = "no events"; return; }
  this.where.textContent = "event " + i + " / " + (m.n - 1) + "  \u00b7  t = " + fmtNum(m.t[i])
    + "  \u00b7  " + this.describe(i);
};

View.prototype.actName = function (id) {
  const a = this.model.inst.get(id);
  return a ? a.label + " #" + id : "#" + id;
};

View.prototype.describe = function (i) {
  const e = this.model.fieldsOf(i);
  switch (e.kind) {
    case "create": return "create " + this.actName(e.id);
    case "end": return "end " + this.actName(e.id) + ": " + e.status + " (" + e.cause + ")"
      + (e.bindings && Object.keys(e.bindings).length ? " <" + fmtBindings(e.bindings,
        this.model.inst.get(e.id) ? this.model.inst.get(e.id).nodes[0] : null) + ">" : "");
    case "read": return this.actName(e.id) + " reads " + e.port + " = " + fmtVal(e.value);
    case "write": return this.actName(e.id) + " writes " + e.port + " = " + fmtVal(e.value);
    case "transfer": return "transfer " + e.via + "." + fmtVal(e.value) + (e.visible ? "" : " (hidden)");
    case "input": return "environment writes " + e.port + "?" + fmtVal(e.value);
    case "output": return "environment reads " + e.port + "!" + fmtVal(e.value);
    case "kill": return this.actName(e.by) + " " + e.op + " kills " + (e.victims || []).map(
      (v) => this.actName(v)).join(", ");
    case "error": return "error in " + (e.id ? this.actName(e.id) : "the environment") + ": " + e.message;
    case "note": return "note " + this.actName(e.id) + ": " + e.message;
    case "stop": return "stop: " + e.status + (e.reason ? " (" + e.reason + ")" : "");
    default: return e.kind;
  }
};

View.prototype.updateEvents = function (i) {
  const m = this.model, box = this.eventsEl;
  box.textContent = "";
  if (!m.n) { box.textContent = "no events"; return; }
  const c = Math.max(0, i);
  const lo = Math.max(0, c - 10), hi = Math.min(m.n - 1, c + 10);
  for (let j = lo; j <= hi; j++) {
    const line = el("div", { class: "ev" + (j === i ? " sel" : "") + " k-" + m.kindName(j),
      "data-i": String(j) });
    line.append(el("span", { class: "i" }, String(j)), el("span", { class: "t" }, fmtNum(m.t[j])),
      el("span", { class: "d" }, this.describe(j)));
    if (!this.cex) line.onclick = () => this.select(j);
    box.appendChild(line);
  }
};

View.prototype.updatePorts = function (i) {
  const m = this.model;
  for (const p of m.portList) {
    let row = this.portEls.get(p.key);
    if (!row) {
      row = el("tr", { "data-port": p.key, class: "port-" + p.kind });
      row.append(el("td", { class: "pn" }, p.label), el("td", { class: "pv" }), el("td", { class: "pt" }));
      this.portsBody.appendChild(row);
      this.portEls.set(p.key, row);
    }
    const j = i < 0 ? -1 : m.portAt(p, i);
    const value = j < 0 ? null : m.fieldsOf(j).value;
    const cell = row.children[1];
    const text = j < 0 ? "\u2013" : fmtVal(value);
    if (cell.textContent !== text) cell.textContent = text;
    cell.dataset.value = j < 0 ? "" : JSON.stringify(value);
    row.children[2].textContent = j < 0 ? "" : "#" + j + " t=" + fmtNum(m.t[j]);
    row.classList.toggle("now", j === i && j >= 0);
    row.classList.toggle("unset", j < 0);
  }
  this.filterPorts();
};

View.prototype.updateDetail = function (i) {
  const d = this.detailEl, m = this.model, node = this.selNode;
  d.textContent = "";
  if (node) {
    d.appendChild(el("div", { class: "dt" }, node.text));
    const st = this.rowEls.get(node.id) ? this.rowEls.get(node.id).dataset.status : "";
    d.appendChild(el("div", null, node.kind + (node.note ? " \u2014 " + node.note : "")
      + (st ? " \u00b7 " + st : "") + " \u00b7 " + node.acts.length + " activation(s)"));
    const a = this.cex ? null : m.actAt(node, i);
    if (a) {
      const ended = a.e >= 0 && a.e <= i;
      d.appendChild(el("div", null, a.label + " #" + a.id + " created at t=" + fmtNum(m.t[a.i])
        + (ended ? ", ended " + endStatus(a.status, a.cause, m.runStatus) + " at t=" + fmtNum(m.t[a.e])
        : ", running") + (a.where ? " on node " + a.where : "")));
      if (a.args && Object.keys(a.args).length) d.appendChild(el("div", null, "parameters: " + fmtBindings(a.args)));
      if (ended && a.bindings && Object.keys(a.bindings).length) {
        d.appendChild(el("div", null, "bindings: " + fmtBindings(a.bindings, node)));
      }
    }
  }
  const b = this.bindsEl;
  b.textContent = "";
  if (this.cex) return;
  let any = false;
  for (const n of m.nodes) {
    if (!n.ends.length) continue;
    const a = m.endedAt(n, i);
    if (!a || !a.bindings || !Object.keys(a.bindings).length) continue;
    any = true;
    const line = el("div", { class: "bind", "data-node": String(n.id) });
    line.append(el("span", { class: "bn" }, n.label), el("span", null, " " + fmtBindings(a.bindings, n)));
    b.appendChild(line);
  }
  if (!any) b.textContent = "none yet";
};

// --------------------------------------------------------------------- header
View.prototype.updateHeader = function () {
  const h = this.data.header, m = this.model;
  const status = this.live && !this.liveDone ? "running" : (m.stopped ? m.runStatus : (h.status || m.runStatus));
  const key = [status, m.n, this.liveDone, m.errors.length].join("|");
  if (this.headKey === key) return;
  this.headKey = key;
  const head = this.head;
  head.textContent = "";
  const top = el("div", { class: "top" });
  top.appendChild(el("span", { class: "title" }, this.data.title || "run"));
  top.appendChild(el("span", { class: "status", id: "status", "data-status": status }, status));
  const time = m.stopped || !this.live ? (h.time !== undefined && h.time !== null ? h.time : m.endTime) : m.endTime;
  top.appendChild(el("span", { class: "fact", id: "final-time" }, "t = " + fmtNum(Number(time) || 0)));
  top.appendChild(el("span", { class: "fact" }, m.n + " events"));
  if (h.seed !== undefined && h.seed !== null) top.appendChild(el("span", { class: "fact" }, "seed " + h.seed));
  if (h.clock) top.appendChild(el("span", { class: "fact" }, h.clock + " time"));
  if (this.live) top.appendChild(el("span", { class: "live", id: "live" }, this.liveDone ? "live run ended" : "live"));
  head.appendChild(top);
  if (h.reason) head.appendChild(el("div", { class: "reason" }, "stopped: " + h.reason));
  if (this.data.tree_note) head.appendChild(el("div", { class: "note" },
    "The tree shows the places the trace names, not the operators: " + this.data.tree_note + "."));
  if (this.cex) {
    const c = this.cex.info;
    const line = el("div", { class: "cex", id: "cex-head" });
    line.appendChild(el("b", null, "counterexample"));
    line.appendChild(document.createTextNode(" to " + (c.property || "?") + " \u00b7 " + (c.kind || "?")
      + " \u00b7 " + this.cex.steps.length + " steps" + (this.cex.loopStart >= 0 ? ", the cycle from step "
      + this.cex.loopStart : "")));
    head.appendChild(line);
  }
  if (status === "stuck" && Array.isArray(h.waiting) && h.waiting.length) {
    const w = el("details", { class: "waiting" });
    w.appendChild(el("summary", null, "stuck: " + h.waiting.length + " waiting"));
    for (const x of h.waiting) w.appendChild(el("div", null, x.name + (x.id ? " (#" + x.id + ")" : "") + " waits for " + x.waits_for));
    head.appendChild(w);
  }
  if (m.errors.length) {
    const box = el("div", { class: "errors", id: "errors" });
    for (const i of m.errors) {
      const e = m.fieldsOf(i);
      const d = el("details", { class: "error", "data-i": String(i) });
      const s = el("summary", null, "error in " + (e.id ? this.actName(e.id) : "the environment")
        + " at t=" + fmtNum(e.t) + ": " + e.message);
      s.onclick = () => this.select(i);
      d.append(s, el("pre", null, e.traceback || "(no traceback)"));
      box.appendChild(d);
    }
    head.appendChild(box);
  }
};

// --------------------------------------------------------------------- search
View.prototype.find = function (q) {
  this.query = q.trim().toLowerCase();
  const query = this.query;
  this.matches = [];
  if (query) for (const n of this.model.nodes) {
    const op = n.kind === "op" || n.kind === "net" || n.kind === "asm";
    let hit = n.label.toLowerCase().indexOf(query) >= 0 ||
      (!op && n.text.toLowerCase().indexOf(query) >= 0);
    if (!hit) for (const p of n.portNames) if (p.toLowerCase().indexOf(query) >= 0) { hit = true; break; }
    if (!hit && n.where) hit = n.where.toLowerCase().indexOf(query) >= 0;
    if (hit) this.matches.push(n);
  }
  for (const [id, row] of this.rowEls) row.classList.toggle("match", this.matches.indexOf(this.model.nodes[id]) >= 0);
  this.matchAt = -1;
  const ports = this.filterPorts();
  this.found.textContent = query ? this.matches.length + " instance(s), " + ports + " port(s)" : "";
  if (this.matches.length) this.nextMatch(1);
  else { this.layout(); this.draw(); }
};

View.prototype.filterPorts = function () {
  const q = this.query;
  let shown = 0;
  for (const [key, row] of this.portEls) {
    const p = this.model.ports.get(key);
    const ok = !q || p.label.toLowerCase().indexOf(q) >= 0;
    row.hidden = !ok;
    if (ok && q) shown++;
  }
  return shown;
};

View.prototype.nextMatch = function (dir) {
  if (!this.matches.length) return;
  this.matchAt = (this.matchAt + dir + this.matches.length) % this.matches.length;
  const node = this.matches[this.matchAt];
  for (let up = node.parent === null ? null : this.model.nodes[node.parent]; up;
    up = up.parent === null ? null : this.model.nodes[up.parent]) up.collapsed = false;
  this.layout();
  this.selectNode(node, true);
  const r = this.rows.find((x) => x.node === node);
  if (r) {
    const view = this.scroll.clientHeight - AXIS;
    if (r.y < this.scroll.scrollTop || r.y + r.h > this.scroll.scrollTop + view) {
      this.scroll.scrollTop = Math.max(0, r.y - view / 3);
    }
  }
  this.found.textContent = this.matches.length + " instance(s) \u00b7 " + (this.matchAt + 1)
    + " of " + this.matches.length + ": " + node.label;
  this.draw();
};

// ------------------------------------------------------------- counterexample
View.prototype.updateSteps = function () {
  const c = this.cex;
  if (!this.stepsBuilt) {
    this.stepsBuilt = true;
    const info = this.cexInfo;
    info.append(el("div", null, "property: " + (c.info.property || "?")),
      el("div", null, (c.info.kind === "lasso" ? "a lasso: the prefix, then a cycle that repeats forever"
        : "a finite run") + (c.info.prefix ? " (" + c.info.prefix.length + " + " + (c.info.cycle || []).length
        + " labels)" : "")));
    c.steps.forEach((s, k) => {
      const cls = "step" + (c.loopStart >= 0 && k >= c.loopStart ? " cycle" : "")
        + (k === c.loopStart ? " loop-start" : "");
      const li = el("li", { class: cls, "data-k": String(k) });
      li.append(el("span", { class: "lab" }, s.label), el("span", { class: "sub" }, s.subterm || ""),
        el("span", { class: "t" }, "t=" + fmtNum(s.t)));
      li.onclick = () => this.select(k);
      this.stepsEl.appendChild(li);
    });
  }
  const items = this.stepsEl.children;
  for (let k = 0; k < items.length; k++) items[k].classList.toggle("sel", k === this.sel);
  const cur = items[this.sel];
  if (cur && cur.scrollIntoView && this.stepsScrolled !== this.sel) {
    this.stepsScrolled = this.sel;
    const box = this.stepsEl;
    if (cur.offsetTop < box.scrollTop || cur.offsetTop > box.scrollTop + box.clientHeight - 20) {
      box.scrollTop = cur.offsetTop - box.clientHeight / 2;
    }
  }
};

// ----------------------------------------------------------------------- live
View.prototype.connect = function (live) {
  const url = live.url + "?from=" + this.model.n + "&vals=" + this.model.vals.length;
  const src = new EventSource(url);
  this.source = src;
  src.onmessage = (ev) => {
    const d = JSON.parse(ev.data);
    const wasLast = this.follow;
    this.model.ingest(d.vals, d.ev, d.extra);
    if (wasLast) this.sel = Math.max(0, this.model.n - 1);
    if (this.timeline.x1 < this.timeline.extent()[1] && wasLast) this.timeline.fit();
    this.scheduleUpdate();
  };
  src.addEventListener("done", (ev) => {
    const d = JSON.parse(ev.data);
    Object.assign(this.data.header, d.header || {});
    this.liveDone = true;
    src.close();
    this.headKey = null;
    this.timeline.fit();
    this.scheduleUpdate();
  });
  src.onerror = () => {
    if (!this.liveDone) { this.liveLost = true; }
  };
};

View.prototype.scheduleUpdate = function () {
  if (this.pendingUpdate) return;
  this.pendingUpdate = true;
  setTimeout(() => { this.pendingUpdate = false; this.update(); }, 100);
};
