// model.js: the run as the page knows it, derived from the events as they arrive.
// The rules are those of robotschemas/viz/web/state.py (the browser tests compare
// the two): a node runs while any of its activations runs, else it has the status of
// the one that ended last; a port shows the last value that passed on it.
"use strict";

const ENV = -1; // the environment's row

function endStatus(status, cause, runStatus) {
  if (cause === "killed") return "killed";
  if (status === "stopped") return runStatus === "stuck" ? "stuck" : "stopped";
  return status;
}

// the last index j with arr[j] <= x (-1 if none); arr ascending
function lastAtOrBefore(arr, x) {
  let lo = 0, hi = arr.length - 1, found = -1;
  while (lo <= hi) {
    const mid = (lo + hi) >> 1;
    if (arr[mid] <= x) { found = mid; lo = mid + 1; } else { hi = mid - 1; }
  }
  return found;
}

function RunModel(data) {
  this.data = data;
  this.header = data.header || {};
  this.kinds = data.kinds;
  this.K = {};
  this.width = [];
  this.pos = [];
  data.kinds.forEach((k, code) => {
    this.K[k] = code;
    const names = data.fields[k];
    this.width[code] = 2 + names.length;
    const p = {};
    names.forEach((f, j) => { p[f] = 2 + j; });
    this.pos[code] = p;
  });
  this.vals = [];
  this.n = 0;
  this.off = [];
  this.flat = [];
  this.kind = [];
  this.t = [];
  this.extra = new Map();
  this.nodes = [];
  this.byKey = new Map();
  this.roots = [];
  this.inst = new Map();
  this.ports = new Map();
  this.portList = [];
  this.arrows = [];
  this.pending = [];
  this.lastWrite = new Map();
  this.errors = [];
  this.envMarks = [];
  this.timeChanges = []; // indices where the time moves on
  this.runStatus = this.header.status || "running";
  this.stopped = false;
  this.endTime = 0;
  this.version = 0; // bumped on every change (the page redraws when it moves)
  (data.tree || []).forEach((nd) => this.addNode(nd));
  this.ingest(data.vals || [], data.ev || [], data.extra || []);
}

RunModel.prototype.addNode = function (nd) {
  const node = Object.assign({
    children: [], acts: [], ends: [], chIdx: [], chSt: [], running: 0, marks: [],
    lanes: [], portNames: new Set(), span: null, depth: 0, collapsed: false,
  }, nd);
  node.id = this.nodes.length;
  this.nodes.push(node);
  if (node.parent !== null && node.parent !== undefined && this.nodes[node.parent]) {
    const up = this.nodes[node.parent];
    up.children.push(node);
    node.depth = up.depth + 1;
  } else {
    node.parent = null;
    this.roots.push(node);
  }
  if (node.up === undefined) node.up = null;
  if (node.alias === undefined) node.alias = null;
  if (node.site !== null && node.site !== undefined) {
    const key = (node.up === null ? "top" : node.up) + ":" + node.site;
    if (!this.byKey.has(key)) this.byKey.set(key, []);
    this.byKey.get(key).push(node);
  }
  return node;
};

// a place the tree did not have: under the node of its enclosing instance
RunModel.prototype.placeNode = function (site, up, label) {
  const sites = this.header.sites || [];
  const text = site >= 0 && site < sites.length ? String(sites[site]) : label;
  return this.addNode({
    parent: up, kind: "inst", label: text, text: text, site: site, up: up,
    note: "placed from the trace",
  });
};

// the nodes of a process created at `site` inside the process `up` (null: at top
// level), as tree.activations says: those with that site inside up's nodes
RunModel.prototype.nodesFor = function (site, up) {
  if (!up) return this.byKey.get("top:" + site) || [];
  const out = [];
  for (const n of up.nodes) {
    const here = n.alias === null ? n.id : n.alias;
    for (const x of this.byKey.get(here + ":" + site) || []) if (out.indexOf(x) < 0) out.push(x);
  }
  return out;
};

RunModel.prototype.f = function (i, name) {
  return this.flat[this.off[i] + this.pos[this.kind[i]][name]];
};
RunModel.prototype.v = function (i, name) {
  const j = this.f(i, name);
  return j === undefined || j < 0 ? null : this.vals[j];
};
RunModel.prototype.kindName = function (i) { return this.kinds[this.kind[i]]; };

RunModel.prototype.ingest = function (vals, flat, extra) {
  for (let j = 0; j < vals.length; j++) this.vals.push(vals[j]);
  for (let j = 0; j < extra.length; j++) this.extra.set(extra[j][0], this.vals[extra[j][1]]);
  let p = 0;
  while (p < flat.length) {
    const code = flat[p];
    const w = this.width[code];
    if (w === undefined) throw new Error("bad event code " + code);
    const i = this.n++;
    this.off.push(this.flat.length);
    for (let j = 0; j < w; j++) this.flat.push(flat[p + j]);
    this.kind.push(code);
    this.t.push(flat[p + 1]);
    if (i > 0 && flat[p + 1] !== this.t[i - 1]) this.timeChanges.push(i);
    this.apply(i);
    p += w;
  }
  this.version++;
};

RunModel.prototype.change = function (node, i, code) {
  const last = node.chIdx.length - 1;
  if (last >= 0 && node.chIdx[last] === i) { node.chSt[last] = code; return; }
  node.chIdx.push(i);
  node.chSt.push(code);
};

RunModel.prototype.widen = function (node, i) {
  for (let n = node; n; n = n.parent === null ? null : this.nodes[n.parent]) {
    if (!n.span) n.span = [i, i];
    else { if (i < n.span[0]) n.span[0] = i; if (i > n.span[1]) n.span[1] = i; }
  }
};

RunModel.prototype.setPort = function (key, label, kind, i) {
  let p = this.ports.get(key);
  if (!p) {
    p = { key: key, label: label, kind: kind, idx: [] };
    this.ports.set(key, p);
    this.portList.push(p);
  }
  p.idx.push(i);
};

RunModel.prototype.apply = function (i) {
  const kind = this.kinds[this.kind[i]];
  const t = this.t[i];
  if (t > this.endTime) this.endTime = t;
  if (kind === "create") {
    const id = this.f(i, "id"), site = this.f(i, "site"), parent = this.f(i, "parent");
    const up = parent >= 0 ? this.inst.get(parent) || null : null;
    let nodes = this.nodesFor(site, up);
    if (!nodes.length) {
      const where = up && up.nodes.length ? up.nodes[0].id : null;
      nodes = [this.placeNode(site, where, String(this.v(i, "label")))];
    }
    const act = { id: id, i: i, e: -1, site: site, nodes: nodes, label: this.v(i, "label"),
      name: this.v(i, "name"), args: this.v(i, "args"), status: null, cause: null,
      bindings: null, error: -1, lane: 0, up: up };
    const extra = this.extra.get(i);
    if (extra && extra.node !== undefined) act.where = String(extra.node);
    this.inst.set(id, act);
    for (const n of nodes) {
      let lane = 0;
      while (lane < n.lanes.length) {
        const lastAct = n.lanes[lane][n.lanes[lane].length - 1];
        if (lastAct.e >= 0) break;
        lane++;
      }
      if (lane === n.lanes.length) n.lanes.push([]);
      n.lanes[lane].push(act);
      act.lane = lane;
      n.acts.push(act);
      n.running++;
      if (act.where) n.where = act.where;
      if (n.running === 1) this.change(n, i, "running");
      this.widen(n, i);
    }
  } else if (kind === "end") {
    const act = this.inst.get(this.f(i, "id"));
    if (!act) return;
    act.e = i;
    act.status = this.v(i, "status");
    act.cause = this.v(i, "cause");
    act.bindings = this.v(i, "bindings");
    for (const n of act.nodes) {
      n.running--;
      n.ends.push(act);
      if (n.running === 0) this.change(n, i, act);
      this.widen(n, i);
    }
  } else if (kind === "read" || kind === "write") {
    const act = this.inst.get(this.f(i, "id"));
    const port = String(this.v(i, "port"));
    const node = act ? act.nodes[0] : null;
    const key = node ? "n" + node.id + "." + port : "s" + (act ? act.site : "?") + "." + port;
    this.setPort(key, (node ? node.label : "?") + "." + port, "node", i);
    if (act) for (const n of act.nodes) { n.marks.push(i); n.portNames.add(port); }
    if (kind === "write") {
      this.lastWrite.set(port, { i: i, node: node });
    } else {
      this.matchRead(i, node, this.f(i, "value"), port);
    }
  } else if (kind === "transfer") {
    const via = String(this.v(i, "via"));
    this.setPort("via." + via, via, "via", i);
    const port = via.slice(via.lastIndexOf(".") + 1);
    const w = this.lastWrite.get(port);
    this.pending.push({ i: i, from: w ? w.node : null, fromI: w ? w.i : i,
      value: this.f(i, "value"), port: port });
    if (this.pending.length > 256) this.pending.shift();
  } else if (kind === "input") {
    const port = String(this.v(i, "port"));
    this.setPort("in." + port, port + " (input)", "in", i);
    this.envMarks.push(i);
    this.pending.push({ i: i, from: ENV, fromI: i, value: this.f(i, "value"), port: port });
    if (this.pending.length > 256) this.pending.shift();
  } else if (kind === "output") {
    const port = String(this.v(i, "port"));
    this.setPort("out." + port, port + " (output)", "out", i);
    this.envMarks.push(i);
    const w = this.lastWrite.get(port);
    if (w && w.node) this.arrows.push({ a: w.i, b: i, from: w.node, to: ENV });
  } else if (kind === "kill") {
    const by = this.inst.get(this.f(i, "by"));
    if (by) for (const n of by.nodes) n.marks.push(i);
  } else if (kind === "error" || kind === "note") {
    const act = this.inst.get(this.f(i, "id"));
    if (kind === "error") { this.errors.push(i); if (act) act.error = i; }
    if (act) for (const n of act.nodes) n.marks.push(i);
    else if (kind === "error") this.envMarks.push(i);
  } else if (kind === "stop") {
    this.runStatus = String(this.v(i, "status"));
    this.stopped = true;
  }
};

// a read takes what a transfer (or the environment) put there: draw it as an arrow
RunModel.prototype.matchRead = function (i, node, value, port) {
  let best = -1;
  for (let j = 0; j < this.pending.length; j++) {
    const p = this.pending[j];
    if (p.value !== value || p.from === node) continue;
    if (p.port === port) { best = j; break; }
    if (best < 0) best = j;
  }
  if (best < 0) return;
  const p = this.pending.splice(best, 1)[0];
  if (p.from !== null) this.arrows.push({ a: p.fromI, b: i, from: p.from, to: node, via: p.i });
};

RunModel.prototype.statusAt = function (node, i) {
  const j = lastAtOrBefore(node.chIdx, i);
  if (j < 0) return "not-started";
  const code = node.chSt[j];
  if (code === "running") return "running";
  return endStatus(code.status, code.cause, this.runStatus);
};

// the last element of arr (ascending by key) whose key is <= x, or null
function lastByKey(arr, key, x) {
  let lo = 0, hi = arr.length - 1, found = -1;
  while (lo <= hi) {
    const mid = (lo + hi) >> 1;
    if (key(arr[mid]) <= x) { found = mid; lo = mid + 1; } else { hi = mid - 1; }
  }
  return found < 0 ? null : arr[found];
}

// the activation of a node created last at or before event i
RunModel.prototype.actAt = function (node, i) { return lastByKey(node.acts, (a) => a.i, i); };
// the activation of a node that ended last at or before event i
RunModel.prototype.endedAt = function (node, i) { return lastByKey(node.ends, (a) => a.e, i); };

RunModel.prototype.portAt = function (p, i) {
  const j = lastAtOrBefore(p.idx, i);
  return j < 0 ? -1 : p.idx[j];
};

// an operator's status: running while a part under it runs, done once all have ended
RunModel.prototype.derivedStatus = function (node, i, own) {
  let started = false;
  const stack = node.children.slice();
  while (stack.length) {
    const n = stack.pop();
    const s = own.get(n.id);
    if (s === "running") return "running";
    if (s !== undefined && s !== "not-started") started = true;
    for (const c of n.children) stack.push(c);
  }
  return started ? "done" : "not-started";
};

RunModel.prototype.statusesAt = function (i) {
  const own = new Map();
  for (const n of this.nodes) if (n.site !== null && n.site !== undefined) {
    own.set(n.id, this.statusAt(n, i));
  }
  const out = new Map(own);
  for (const n of this.nodes) if (!own.has(n.id)) out.set(n.id, this.derivedStatus(n, i, own));
  return out;
};

RunModel.prototype.fieldsOf = function (i) {
  const kind = this.kinds[this.kind[i]];
  const out = { kind: kind, t: this.t[i] };
  for (const name of this.data.fields[kind]) {
    const raw = this.f(i, name);
    if (name === "id" || name === "parent" || name === "site" || name === "by") {
      out[name] = raw < 0 ? null : raw;
    } else if (name === "visible") {
      out[name] = raw === 1;
    } else {
      out[name] = raw < 0 ? null : this.vals[raw];
    }
  }
  const extra = this.extra.get(i);
  if (extra) Object.assign(out, extra);
  return out;
};

// the next index after i whose time differs (or the last index)
RunModel.prototype.nextTime = function (i) {
  const j = lastAtOrBefore(this.timeChanges, i);
  const k = j + 1;
  return k < this.timeChanges.length ? this.timeChanges[k] : this.n - 1;
};
// the last index of the previous time (or 0)
RunModel.prototype.prevTime = function (i) {
  const j = lastAtOrBefore(this.timeChanges, i);
  const start = j < 0 ? 0 : this.timeChanges[j];
  return start > 0 ? start - 1 : 0;
};
