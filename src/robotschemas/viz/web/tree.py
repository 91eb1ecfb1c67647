"""The plan as a tree of its operators and instances, tied to the places of a trace.

A kernel trace names, for every process it creates, the *site* it comes from (an index
into the header's ``sites``: the text of one instance or primitive of the plan) and the
enclosing instance (``parent``).  Operators are not recorded.  The tree is made from
the program's term, with the body of every defined schema under its instance, and each
instance or primitive node gets the site whose text it has.  A created process belongs
to the nodes with its site inside the node of its enclosing instance (``up``; at top
level, those outside every instance node): see :func:`activations`.

Sites are matched by their text, in the order the plan's compiler allocates them: the
body of a definition comes after the site of its first instance, and the places of one
body are taken left to right.  Where a term is one SI by Definition 7 (it occurs in
two flattened components of one concurrent scope, with its ports on the components
that hold it), every node of that term in the scope gets the one site.  A defined
schema used inside its own body (recursion) is expanded once more below itself;
deeper levels show in that copy.  A creation that no node matches (the page's script
checks every one) gets a node of its own under its enclosing instance's node.

Examples
--------
>>> from ...loader import parse_text, resolve_target
>>> prog = parse_text("port a, b\\nT = IN[a]<v> : OUT[b, v] ; IN[a]<w>")
>>> model, term = resolve_target(prog, "T", None)
>>> nodes = plan_tree(model, term, ["T", "IN[a]<v>", "OUT[b, v]", "IN[a]<w>"])
>>> [(n.label, n.site, n.up) for n in nodes]
[('T', 0, None), (';', None, 0), (':', None, 0), ('IN[a]<v>', 1, 0), ('OUT[b, v]', 2, 0), \
('IN[a]<w>', 3, 0)]
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Any

from ...syntax import ast as A
from ...syntax.interface import is_concurrent, term_interface
from ...syntax.model import Model
from ...syntax.printer import format_term

__all__ = ["MAX_NODES", "TreeNode", "activations", "instance_tree", "match_steps", "plan_tree",
           "site_text"]

#: the tree stops expanding definition bodies past this many nodes (the page then adds
#: the places it meets in the trace as they come)
MAX_NODES = 4000

_OP_NAMES = {";": "sequence", ":": "precondition", "::": "async recurrence",
             ":;": "sync recurrence", "#": "transcondition", "##": "transcondition (one way)"}


@dataclass(frozen=True)
class TreeNode:
    """One node of the plan tree.

    ``kind`` is ``op`` (an operator), ``net`` or ``asm`` (a network, an assemblage),
    ``prim`` (a primitive), ``inst`` (an instance of a basic schema or automaton) or
    ``def`` (an instance of a defined schema, with its body below it).  ``site`` is the
    trace's place of a ``prim``/``inst``/``def`` node (None: not matched, or an
    operator); ``up`` the id of the enclosing ``def`` node (None at top level).  A
    ``def`` node of a recursive call that is not expanded again has as ``alias`` the
    node above it whose body stands for its own.
    """

    id: int
    parent: int | None
    kind: str
    label: str
    text: str
    site: int | None = None
    up: int | None = None
    note: str = ""
    results: tuple[str, ...] = ()  # the names an instance or primitive binds
    alias: int | None = None

    def to_json(self) -> dict[str, Any]:
        return asdict(self)


def site_text(t: A.Instance | A.Primitive) -> str:
    """The text the kernel records as the site of ``t`` (an instance without its ports
    and results; a primitive as written).

    >>> from ...syntax.parser import parse_term
    >>> site_text(parse_term("Tray<t>")), site_text(parse_term("IN[a]<v>"))
    ('Tray', 'IN[a]<v>')
    """
    if isinstance(t, A.Instance):
        return format_term(A.Instance(t.name, t.args))
    return format_term(t)


def _children(t: A.Term) -> list[A.Term]:
    if isinstance(t, A.Compose):
        return [t.left, t.right]
    if isinstance(t, A.Network | A.Assemblage):
        return list(t.components)
    return []


def _body(model: Model, t: A.Term) -> tuple[str, A.Term] | None:
    if not isinstance(t, A.Instance):
        return None
    info = model.schemas.get(t.name)
    if info is None or info.kind not in ("defined", "restriction") or info.body is None:
        return None
    return t.name, info.body


Path = tuple[int, ...]


def _key(t: A.Instance | A.Primitive) -> str:
    """The text of a place as one SI of Definition 7 names it: a primitive without its
    label and with its results renamed ``__r0, ...`` (an instance's site text has
    neither anyway)."""
    if isinstance(t, A.Primitive):
        return format_term(A.Primitive(t.name, t.args, tuple(
            f"__r{i}" for i in range(len(t.results)))))
    return site_text(t)


class _Scope:
    """A concurrent scope of Definition 7 and the places that are one SI in it."""

    def __init__(self, model: Model, node: A.Term) -> None:
        flat: list[tuple[int, A.Term]] = []

        def flatten(t: A.Term, direct: int) -> None:
            if is_concurrent(t):
                for c in _children(t):
                    flatten(c, direct)
            else:
                flat.append((direct, t))

        comps = _children(node)
        for d, c in enumerate(comps):
            flatten(c, d)
        seen: dict[str, set[int]] = {}
        fits: dict[str, bool] = {}
        for fi, (d, c) in enumerate(flat):
            for leaf in A.subterms(c):
                if isinstance(leaf, A.Instance | A.Primitive):
                    k = _key(leaf)
                    seen.setdefault(k, set()).add(fi)
                    fits[k] = fits.get(k, True) and _fits(model, leaf, comps[d])
        #: the keys that are one SI here (in two flattened components, ports on them)
        self.shared = {k for k, where in seen.items() if len(where) > 1 and fits[k]}
        self.site: dict[str, int | None] = {}


def _fits(model: Model, t: A.Term, component: A.Term) -> bool:
    """Whether the ports of ``t`` are ports of ``component`` (else a connection or an
    assemblage inside it takes them, and Definition 7 is not applied)."""
    inner = term_interface(t, model, strict=False)
    outer = term_interface(component, model, strict=False)
    return set(inner.ins) <= set(outer.ins) and set(inner.outs) <= set(outer.outs)


class _Sites:
    """Which site each place of each body has (by text, in allocation order)."""

    def __init__(self, model: Model, sites: list[str]) -> None:
        self.model = model
        self.by_text: dict[str, list[int]] = {}
        for i, text in enumerate(sites):
            self.by_text.setdefault(text, []).append(i)
        self.taken: set[int] = set()
        self.of: dict[tuple[str, Path], int | None] = {}

    def new(self, t: A.Instance | A.Primitive, after: int | None) -> int | None:
        texts = {site_text(t), _key(t)}
        candidates = sorted(s for text in texts for s in self.by_text.get(text, []))
        for s in candidates:
            if s not in self.taken and (after is None or s > after):
                self.taken.add(s)
                return s
        return candidates[-1] if candidates else None

    def pick(self, t: A.Instance | A.Primitive, scopes: tuple[_Scope, ...],
             after: int | None) -> int | None:
        key = _key(t)
        for scope in scopes:  # the outermost scope that shares it wins
            if key in scope.shared:
                if key not in scope.site:
                    scope.site[key] = self.new(t, after)
                return scope.site[key]
        return self.new(t, after)


def _assign(t: A.Term, body: str, after: int | None, sites: _Sites, seen: set[str]) -> None:
    """Give every place of a body a site, in the order the compiler allocates them."""
    # (term, path, scopes around it, whether it is a component of a concurrent term)
    stack: list[tuple[A.Term, Path, tuple[_Scope, ...], bool]] = [(t, (), (), False)]
    while stack:
        node, p, scopes, in_concurrent = stack.pop()
        if isinstance(node, A.Instance | A.Primitive):
            site = sites.pick(node, scopes, after)
            sites.of[(body, p)] = site
            inner = _body(sites.model, node)
            if inner is not None and inner[0] not in seen:
                seen.add(inner[0])
                _assign(inner[1], inner[0], site, sites, seen)
            continue
        concurrent = is_concurrent(node)
        if concurrent and not in_concurrent:  # a new scope; nested ones are flattened
            scopes = (*scopes, _Scope(sites.model, node))
        kids = _children(node)
        for i in reversed(range(len(kids))):
            stack.append((kids[i], (*p, i), scopes, concurrent))


def plan_tree(model: Model, term: A.Term, sites: list[str]) -> list[TreeNode]:
    """The tree of ``term`` (pre-order, parents first) with its places matched to
    ``sites`` (the trace header's list)."""
    where = _Sites(model, sites)
    _assign(term, "", None, where, set())
    nodes: list[TreeNode] = []

    def add(t: A.Term, body: str, path: Path, parent: int | None, up: int | None,
            open_bodies: dict[tuple[str, int | None], int]) -> None:
        if len(nodes) >= MAX_NODES:
            return
        nid = len(nodes)
        text = format_term(t)
        if isinstance(t, A.Instance | A.Primitive):
            site = where.of.get((body, path))
            inner = _body(model, t)
            kind = "prim" if isinstance(t, A.Primitive) else ("def" if inner else "inst")
            key = (inner[0], site) if inner else None
            alias = open_bodies.get(key) if key is not None else None
            note = "recursive: its runs below show in the copy above" if alias is not None \
                else ""
            nodes.append(TreeNode(nid, parent, kind, text, text, site, up, note,
                                  tuple(t.results), alias))
            if inner is not None and key is not None and alias is None:
                add(inner[1], inner[0], (), nid, nid, {**open_bodies, key: nid})
            return
        if isinstance(t, A.Compose):
            label, kind = t.op, "op"
            note = _OP_NAMES.get(t.op, "")
        else:
            kind = "asm" if isinstance(t, A.Assemblage) else "net"
            label = "[ ]" if kind == "asm" else "( , )"
            note = "assemblage" if kind == "asm" else "network"
        nodes.append(TreeNode(nid, parent, kind, label, text, None, up, note))
        for i, child in enumerate(_children(t)):
            add(child, body, (*path, i), nid, up, open_bodies)

    add(term, "", (), None, None, {})
    return nodes


def activations(nodes: list[TreeNode], events: list[dict[str, Any]]
                ) -> tuple[dict[int, list[int]], list[dict[str, Any]]]:
    """The nodes of every created process (by its id), and the creations that no node
    has: a process belongs to the nodes with its site inside the nodes of its parent
    (a recursive call's node stands for the copy it aliases)."""
    by_key: dict[tuple[int | None, int], list[int]] = {}
    for n in nodes:
        if n.site is not None:
            by_key.setdefault((n.up, n.site), []).append(n.id)
    node_of: dict[int, list[int]] = {}
    missing: list[dict[str, Any]] = []
    for e in events:
        if e.get("kind") != "create":
            continue
        parent = e.get("parent")
        site = int(e.get("site", -1))
        if parent is None or parent not in node_of:
            found = by_key.get((None, site), [])
        else:
            found = []
            for up in node_of[parent]:
                here = nodes[up].alias if nodes[up].alias is not None else up
                found += [x for x in by_key.get((here, site), []) if x not in found]
        node_of[e["id"]] = found
        if not found:
            missing.append(e)
    return node_of, missing


def instance_tree(events: list[dict[str, Any]], sites: list[str]) -> list[TreeNode]:
    """The tree when the program is not at hand: one node per place that the trace
    creates processes at, under the node of its enclosing instance."""
    nodes: list[TreeNode] = []
    key_of: dict[tuple[int | None, int], int] = {}
    node_of: dict[int, int] = {}
    for e in events:
        if e.get("kind") != "create":
            continue
        site = int(e.get("site", -1))
        parent = e.get("parent")
        up = node_of.get(parent) if parent is not None else None
        key = (up, site)
        if key not in key_of:
            text = sites[site] if 0 <= site < len(sites) else str(e.get("label",
                                                                          e.get("name")))
            key_of[key] = len(nodes)
            nodes.append(TreeNode(len(nodes), up, "inst", text, text, site, up))
        node_of[e["id"]] = key_of[key]
    return nodes


def match_steps(nodes: list[TreeNode], subterms: list[str]) -> list[int | None]:
    """For each step's subterm (a counterexample's text), the tree node that has that
    text, or else the smallest node whose text contains it; None when none does."""
    exact: dict[str, int] = {}
    for n in nodes:
        exact.setdefault(n.text, n.id)
    out: list[int | None] = []
    for sub in subterms:
        found = exact.get(sub)
        if found is None and sub:
            inside = [n for n in nodes if sub in n.text]
            found = min(inside, key=lambda n: len(n.text)).id if inside else None
        out.append(found)
    return out
