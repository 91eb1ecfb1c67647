"""Placement: which node runs which instances, from ``--place NAME=NODE`` and from the
program's deployment lines (``//! place NAME = NODE``), and the blueprint of an instance
placed on another node.

The plan is compiled on every node with the same placement, so the blueprints, and
their sites, are the same everywhere; each node wraps the instances placed elsewhere in
a :class:`RemoteBP` and keeps, by site, the blueprints of those placed on itself (which
it starts when their holder asks).

Examples
--------
>>> parse_place("Ring=bell")
('Ring', 'bell')
>>> [(d.kind, d.args) for d in deployment_lines("// x\\n//! place Ring = bell\\n")]
[('place', ('Ring', 'bell'))]
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from ..errors import Diagnostic, RSError, RSStaticError, Span
from ..kernel._plan import BP, InstBP
from ..semantics import lower as L
from ..syntax import ast as A
from ..syntax.model import Model

__all__ = ["COORDINATOR", "Deployment", "NodePlacement", "RemoteBP", "check_placement",
           "deployment_lines", "node_name", "parse_place"]

#: the node name of the coordinator (``rs run`` itself)
COORDINATOR = "main"

_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_-]*\Z")


def node_name(text: str, what: str = "node") -> str:
    """``text`` if it is a valid node name (letters, digits, ``_`` and ``-``), else an
    error naming it."""
    if not _NAME.match(text):
        raise RSError(f"bad {what} name {text!r}: use letters, digits, '_' and '-', "
                      "starting with a letter")
    return text


def parse_place(text: str) -> tuple[str, str]:
    """``NAME=NODE`` as ``(name, node)``."""
    name, eq, node = (part.strip() for part in text.partition("="))
    if not eq or not name.isidentifier() or not node:
        raise RSError(f"bad placement {text!r}: expected NAME=NODE, e.g. Ring=bell")
    return name, node_name(node)


@dataclass(frozen=True)
class Deployment:
    """One deployment line of a program: ``//! place NAME = NODE`` or ``//! ros2 PORT =
    /topic : pkg/msg/Type [field]``."""

    kind: str
    args: tuple[str, ...]
    span: Span


_LINE = re.compile(r"^[ \t]*//![ \t]*(?P<rest>.*)$")
_PLACE = re.compile(r"place\s+(?P<name>\S+)\s*=\s*(?P<node>\S+)\s*$")
_ROS = re.compile(r"ros2\s+(?P<port>\S+)\s*=\s*(?P<topic>/\S*)\s*:\s*(?P<type>\S+)"
                  r"(?:\s+(?P<field>\S+))?\s*$")


def deployment_lines(source: str, file: str = "<input>") -> list[Deployment]:
    """The deployment lines of ``source`` (comments the language ignores).

    Raises :class:`RSStaticError` (``FILE:LINE:COL: error: ...``) for a line that starts
    with ``//!`` but says nothing this module knows."""
    out: list[Deployment] = []
    bad: list[Diagnostic] = []
    for i, line in enumerate(source.splitlines(), 1):
        m = _LINE.match(line)
        if m is None:
            continue
        rest = m.group("rest")
        col = m.start("rest") + 1
        span = Span(file, i, col, i, len(line) + 1)
        p = _PLACE.match(rest)
        if p is not None and p.group("name").isidentifier() and _NAME.match(p.group("node")):
            out.append(Deployment("place", (p.group("name"), p.group("node")), span))
            continue
        r = _ROS.match(rest)
        if r is not None:
            out.append(Deployment("ros2", (r.group("port"), r.group("topic"),
                                           r.group("type"), r.group("field") or ""), span))
            continue
        bad.append(Diagnostic("error", "a deployment line is '//! place NAME = NODE' or "
                              "'//! ros2 PORT = /topic : pkg/msg/Type [field]'", span))
    if bad:
        raise RSStaticError(bad)
    return out


def check_placement(model: Model, place: Mapping[str, str]) -> list[str]:
    """Check that every placed name is a schema or an instance label of the program;
    the warnings (a name the program has but no definition of it uses) are returned.

    Raises :class:`RSError` naming the first unknown name."""
    labels = {s.label for info in model.schemas.values() if info.body is not None
              for s in A.subterms(info.body) if isinstance(s, A.Instance) and s.label}
    used = {s.name for info in model.schemas.values() if info.body is not None
            for s in A.subterms(info.body) if isinstance(s, A.Instance)}
    warnings = []
    for name, node in place.items():
        if name in model.schemas or name in labels:
            if name in model.schemas and name not in used and name not in labels:
                warnings.append(f"--place {name}={node}: no definition of the program uses "
                                f"'{name}' (it is placed only if the plan run is '{name}' "
                                "itself, which always runs in the coordinator)")
            continue
        have = ", ".join(sorted(set(model.schemas) | labels)) or "none"
        raise RSError(f"--place {name}={node}: '{name}' is neither a schema nor an instance "
                      f"label of the program (it has: {have})")
    return warnings


class RemoteBP(BP):
    """An instance placed on another node: what its holder needs to start it there
    (the arguments, ports and results of the instance's own blueprint ``inner``)."""

    __slots__ = (
        "arg_fns",
        "cls",
        "inner",
        "ins",
        "node",
        "port_map",
        "result_map",
        "schema",
        "site",
        "text",
    )

    def __init__(self, cls: type, inner: InstBP, node: str, ins: frozenset[str]) -> None:
        self.cls = cls
        self.inner = inner
        self.node = node
        self.ins = ins  # the declared ports the instance reads (the others it writes)
        self.schema, self.text, self.site = inner.schema, inner.text, inner.site
        self.port_map, self.result_map, self.arg_fns = (inner.port_map, inner.result_map,
                                                        inner.arg_fns)


class NodePlacement:
    """The placement seen from node ``here`` (implements ``kernel._plan.Placement``).

    ``place`` maps a schema name or an instance label to a node; a label wins over the
    schema's name.  ``remote_cls`` is the process class of a remote instance."""

    def __init__(self, model: Model, place: Mapping[str, str], here: str,
                 remote_cls: type) -> None:
        self.model = model
        self.place = dict(place)
        self.here = here
        self.remote_cls = remote_cls
        #: the blueprints of the instances placed here, by site (what holders start)
        self.local: dict[int, InstBP] = {}
        #: every node an instance of the plan is placed on
        self.nodes: set[str] = set()
        #: the node of every placed site (what runs inside it stays there unless placed)
        self.sites: dict[int, str] = {}

    def node_of(self, n: L.Inst) -> str | None:
        if n.label is not None and n.label in self.place:
            return self.place[n.label]
        return self.place.get(n.schema)

    def wrap(self, n: L.Inst, bp: InstBP) -> BP:
        node = self.node_of(n)
        if node is None:
            return bp
        self.nodes.add(node)
        self.sites[bp.site] = node
        if node == self.here:
            self.local[bp.site] = bp
            return bp
        info = self.model.schemas[n.schema]
        return RemoteBP(self.remote_cls, bp, node, frozenset(info.ins))


def describe_placement(place: Mapping[str, str]) -> dict[str, Any]:
    """The placement as the trace header records it: node -> names placed there."""
    out: dict[str, list[str]] = {}
    for name, node in sorted(place.items()):
        out.setdefault(node, []).append(name)
    return out
