"""What a BehaviorTree.CPP XML file says, as small immutable data.

A :class:`Document` holds the trees of one file (``<BehaviorTree ID=...>``), the
``main_tree_to_execute`` and the node models (``<TreeNodesModel>``, of the same file or
of a ``--models`` file).  Every element keeps its :class:`~robotschemas.errors.Span` in
the XML file, so that the importer's errors and the generated RS names lead back to it.

Examples
--------
>>> n = Element("Sequence", (("name", "root"),), (), Span("t.xml", 3, 5, 3, 14))
>>> n.attr("name"), n.attr("missing", "-"), n.where
('root', '-', 't.xml:3:5')
"""

from __future__ import annotations

from dataclasses import dataclass, field

from ..errors import Span

__all__ = ["Document", "Element", "NodeModel", "PortModel"]


@dataclass(frozen=True)
class Element:
    """One XML element of a tree: its tag (the node's ID), attributes in file order,
    children, and where it is.  ``category`` is the format-3 wrapper it came from
    (``<Action ID="X"/>`` is element ``X`` with category ``Action``), else ``""``."""

    tag: str
    attrs: tuple[tuple[str, str], ...]
    children: tuple[Element, ...]
    span: Span
    category: str = ""

    def attr(self, name: str, default: str | None = None) -> str | None:
        for k, v in self.attrs:
            if k == name:
                return v
        return default

    def has(self, name: str) -> bool:
        return any(k == name for k, _ in self.attrs)

    @property
    def where(self) -> str:
        return f"{self.span.file}:{self.span.line}:{self.span.col}"


@dataclass(frozen=True)
class PortModel:
    """A port of a node model: ``direction`` is ``input``, ``output`` or ``inout``."""

    name: str
    direction: str
    type: str = ""
    default: str | None = None


@dataclass(frozen=True)
class NodeModel:
    """A node declared in a TreeNodesModel: its category (``Action``, ``Condition``,
    ``Control``, ``Decorator``, ``SubTree``) and ports."""

    id: str
    category: str
    ports: tuple[PortModel, ...]
    span: Span


@dataclass(frozen=True)
class Document:
    """The trees of one file, the tree to execute, the node models, the format."""

    file: str
    trees: dict[str, Element]  # tree ID -> the tree's root element
    tree_spans: dict[str, Span]
    main: str | None
    models: dict[str, NodeModel] = field(default_factory=dict)
    format: int = 4
