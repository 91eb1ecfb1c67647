"""The plan as a tree of its operators and instances, tied to the places of a trace.

A kernel trace names, for every process it creates, the *site* it comes from (an index
into the header's ``sites``: the text of one instance or primitive of the plan) and the
enclosing instance (``parent``).  Operators are not recorded.  The tree is made from
the program's term, with the body of every defined schema under its instance, and each
instance or primitive node gets the site whose text it has.  A created process belongs
to the nodes with its site inside the node of its enclosing instance (``up``; at top
level, those outside every instance node): see :func:`activations`.

The sites are found by lowering the term as both engines do and allocating them in
the kernel's order (checked against the trace's list: a plan that has changed since
is not matched, and the page then shows only the places the trace names).  Terms
that are one SI by Definition 7 get the one site.  A defined schema used inside its
own body (recursion) is expanded once more below itself; deeper levels show in that
copy.  A creation that no node matches (the page's script checks every one) gets a
node of its own under its enclosing instance's node.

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

from ...errors import RSError
from ...syntax import ast as A
from ...syntax.interface import is_concurrent
from ...syntax.model import Model
from ...syntax.printer import format_term

__all__ = ["MAX_NODES", "PlacesUnknown", "TreeNode", "activations", "instance_tree",
           "match_steps", "plan_tree", "site_text"]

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


class PlacesUnknown(RSError):
    """The plan's places cannot be matched to the trace's sites."""


def _lowered(model: Model, term: A.Term) -> tuple[Any, Any]:
    """The plan lowered as both engines lower it (one pass, ``semantics/lower.py``)."""
    from ...semantics import lower as L
    from ...syntax.check import bound_names

    low = L.Lowering(model)
    return low, low.lower(term, frozenset(bound_names(term)))


def _allocate(low: Any, root: Any) -> tuple[dict[int, int], list[str], dict[int, Any]]:
    """The site of every lowered leaf and instance (by ``id``), in the order the
    kernel's plan builder allocates them: a part's own site, then (the first time) the
    body of its definition; the components of a composite left to right, then the
    shared terms of its Definition 7 scope.  Also the texts in that order, and the
    scopes by id."""
    from ...semantics import lower as L

    site_of: dict[int, int] = {}
    texts: list[str] = []
    scopes: dict[int, Any] = {}
    built: set[str] = set()
    stack: list[Any] = [root]
    while stack:
        n = stack.pop()
        if isinstance(n, L.Leaf | L.Inst):
            site_of[id(n)] = len(texts)
            texts.append(n.text)
            if isinstance(n, L.Inst) and n.kind in ("defined", "restriction") and \
                    n.schema not in built:
                built.add(n.schema)
                stack.append(low.body(n.schema))
        elif isinstance(n, L.Seq | L.Loop):
            stack += [n.right, n.left]
        elif isinstance(n, L.Conc):
            later = list(n.comps)
            if n.scope is not None:
                scopes[n.scope.id] = n.scope
                later += [s.term for s in n.scope.shared.values()]
            stack += reversed(later)
    return site_of, texts, scopes


def plan_tree(model: Model, term: A.Term, sites: list[str] | None) -> list[TreeNode]:
    """The tree of ``term`` (pre-order, parents first) with its places matched to
    ``sites`` (the trace header's list; None: a trace without places, such as a
    counterexample, and no node gets a site).

    The term is lowered as the engines lower it, and the lowered parts are given
    their sites in the order the kernel allocates them; the lowered plan follows the
    term's structure, so walking both side by side ties each place of the term to its
    site (an occurrence of a shared SI to the shared term's).  Raises
    :class:`PlacesUnknown` when the sites so allocated are not ``sites``.
    """
    from ...semantics import lower as L

    low, root = _lowered(model, term)
    site_of, texts, scopes = _allocate(low, root)
    if sites is None:
        site_of = {}
    elif texts != list(sites):
        raise PlacesUnknown("the plan's places are not those of the trace (the plan or "
                            "the kernel has changed since it was recorded)")
    nodes: list[TreeNode] = []

    def add(t: A.Term, n: Any, parent: int | None, up: int | None,
            open_bodies: dict[tuple[str, int | None], int]) -> None:
        if len(nodes) >= MAX_NODES:
            return
        while isinstance(n, L.Ref):  # an occurrence of a shared SI: the shared term
            n = scopes[n.scope_id].shared[n.key_id].term
        nid = len(nodes)
        text = format_term(t)
        if isinstance(t, A.Instance | A.Primitive):
            site = site_of.get(id(n))
            inner = _body(model, t)
            kind = "prim" if isinstance(t, A.Primitive) else ("def" if inner else "inst")
            key = (inner[0], site) if inner else None
            alias = open_bodies.get(key) if key is not None else None
            note = "recursive: its runs below show in the copy above" if alias is not None \
                else ""
            nodes.append(TreeNode(nid, parent, kind, text, text, site, up, note,
                                  tuple(t.results), alias))
            if inner is not None and key is not None and alias is None:
                add(inner[1], low.body(inner[0]), nid, nid, {**open_bodies, key: nid})
            return
        if isinstance(t, A.Compose) and not is_concurrent(t):
            label, kind, parts = t.op, "op", [n.left, n.right]
        elif isinstance(t, A.Compose):
            label, kind, parts = t.op, "op", list(n.comps)
        else:
            kind = "asm" if isinstance(t, A.Assemblage) else "net"
            label, parts = ("[ ]" if kind == "asm" else "( , )"), list(n.comps)
        note = _OP_NAMES.get(label, "assemblage" if kind == "asm" else
                             "network" if kind == "net" else "")
        nodes.append(TreeNode(nid, parent, kind, label, text, None, up, note))
        for child, part in zip(_children(t), parts, strict=True):
            add(child, part, nid, up, open_bodies)

    add(term, root, None, None, {})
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
