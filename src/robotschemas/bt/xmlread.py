"""Reading BehaviorTree.CPP XML (format 4, and format 3) safely, with positions.

The XML is parsed with defusedxml: no DTD, no entity declarations, no external
references (a "billion laughs" file is refused, not expanded).  Every element keeps its
line and column, so every error of the importer is located:
``tree.xml:LINE:COL: error: message``.

Format 3 differs from format 4 in that its root has no ``BTCPP_format="4"``, and nodes
may be written ``<Action ID="SaySomething"/>`` (also ``Condition``, ``Control``,
``Decorator``); :func:`read_document` reads both into the same :class:`Element` trees
(the format-3 wrapper becomes the element's ``category``).

Examples
--------
>>> doc = read_document("t.xml", '''<root BTCPP_format="4" main_tree_to_execute="M">
...   <BehaviorTree ID="M"><Sequence><A/><B x="1"/></Sequence></BehaviorTree>
... </root>''')
>>> doc.main, doc.format, [c.tag for c in doc.trees["M"].children]
('M', 4, ['A', 'B'])
>>> doc.trees["M"].children[1].span.line
2
"""

from __future__ import annotations

from typing import Any
from xml.etree.ElementTree import Element as XElement

import defusedxml.ElementTree as SafeET
from defusedxml import DefusedXmlException

from ..errors import RSSyntaxError, Span
from .model import Document, Element, NodeModel, PortModel

__all__ = ["read_document", "read_models"]

#: format-3 wrappers: <Action ID="X"/> is node X
WRAPPERS = ("Action", "Condition", "Control", "Decorator")
PORT_TAGS = {"input_port": "input", "output_port": "output", "inout_port": "inout"}
MODEL_TAGS = ("Action", "Condition", "Control", "Decorator", "SubTree")


class _Parser(SafeET.DefusedXMLParser):  # type: ignore[misc]
    """defusedxml's parser, recording where each element starts."""

    def __init__(self) -> None:
        super().__init__(forbid_dtd=True, forbid_entities=True, forbid_external=True)
        self.positions: dict[XElement, tuple[int, int]] = {}
        expat = self.parser
        start = expat.StartElementHandler

        def record(tag: str, attrs: Any) -> XElement:
            where = (expat.CurrentLineNumber, expat.CurrentColumnNumber + 1)
            el: XElement = start(tag, attrs)
            self.positions[el] = where
            return el

        expat.StartElementHandler = record


def _parse(path: str, text: str) -> tuple[XElement, dict[XElement, tuple[int, int]]]:
    parser = _Parser()
    try:
        parser.feed(text)
        root = parser.close()
    except SafeET.ParseError as e:
        line, col = getattr(e, "position", (1, 0))
        message = str(e).split(": line")[0]
        raise RSSyntaxError(f"malformed XML: {message}", Span(path, line, col + 1,
                                                               line, col + 2)) from None
    except DefusedXmlException as e:
        line = parser.parser.CurrentLineNumber
        col = parser.parser.CurrentColumnNumber + 1
        kind = type(e).__name__.replace("Forbidden", "")
        raise RSSyntaxError(f"refused: the XML declares {kind.lower() or 'an entity'} "
                            "(DTDs and entities are not read, for safety)",
                            Span(path, line, col, line, col + 1)) from None
    return root, parser.positions


def _span(path: str, el: XElement, pos: dict[XElement, tuple[int, int]]) -> Span:
    line, col = pos.get(el, (0, 0))
    return Span(path, line, col, line, col + 1 + len(el.tag))


def _element(path: str, el: XElement, pos: dict[XElement, tuple[int, int]]) -> Element:
    span = _span(path, el, pos)
    tag, category = el.tag, ""
    attrs = tuple(el.attrib.items())
    if tag in WRAPPERS and "ID" in el.attrib:
        category, tag = tag, el.attrib["ID"]
        attrs = tuple((k, v) for k, v in attrs if k != "ID")
    children = tuple(_element(path, c, pos) for c in el if isinstance(c.tag, str))
    return Element(tag, attrs, children, span, category)


def read_document(path: str, text: str) -> Document:
    """The trees, main tree, node models and format of the XML ``text`` of ``path``."""
    root, pos = _parse(path, text)
    if root.tag != "root":
        raise RSSyntaxError(f"expected a <root> element, found <{root.tag}>",
                            _span(path, root, pos))
    fmt_text = root.attrib.get("BTCPP_format")
    if fmt_text not in (None, "3", "4"):
        raise RSSyntaxError(f"unknown BTCPP_format {fmt_text!r} (this importer reads 3 "
                            "and 4)", _span(path, root, pos))
    fmt = 4 if fmt_text == "4" else 3
    trees: dict[str, Element] = {}
    spans: dict[str, Span] = {}
    models: dict[str, NodeModel] = {}
    unnamed = 0
    for child in root:
        if not isinstance(child.tag, str):
            continue
        if child.tag == "BehaviorTree":
            tid = child.attrib.get("ID")
            if tid is None:
                unnamed += 1
                tid = "MainTree" if unnamed == 1 else f"MainTree{unnamed}"
            span = _span(path, child, pos)
            if tid in trees:
                raise RSSyntaxError(f"a second <BehaviorTree ID=\"{tid}\"> (the first is "
                                    f"at line {spans[tid].line})", span)
            nodes = [c for c in child if isinstance(c.tag, str)]
            if len(nodes) != 1:
                raise RSSyntaxError(f"<BehaviorTree ID=\"{tid}\"> must have exactly one "
                                    f"root node, it has {len(nodes)}", span)
            trees[tid] = _element(path, nodes[0], pos)
            spans[tid] = span
        elif child.tag == "TreeNodesModel":
            models.update(_models(path, child, pos))
        elif child.tag == "include":
            raise RSSyntaxError("<include> is not supported: give the included trees in "
                                "one file", _span(path, child, pos))
    main = root.attrib.get("main_tree_to_execute")
    if main is not None and main not in trees:
        raise RSSyntaxError(f"main_tree_to_execute names '{main}', but no <BehaviorTree> "
                            f"has that ID (trees: {', '.join(trees) or 'none'})",
                            _span(path, root, pos))
    if main is None and len(trees) == 1:
        main = next(iter(trees))
    return Document(path, trees, spans, main, models, fmt)


def _models(path: str, el: XElement, pos: dict[XElement, tuple[int, int]]
            ) -> dict[str, NodeModel]:
    out: dict[str, NodeModel] = {}
    for node in el:
        if not isinstance(node.tag, str):
            continue
        span = _span(path, node, pos)
        if node.tag not in MODEL_TAGS:
            raise RSSyntaxError(f"unknown element <{node.tag}> in <TreeNodesModel> "
                                f"(expected one of {', '.join(MODEL_TAGS)})", span)
        nid = node.attrib.get("ID")
        if nid is None:
            raise RSSyntaxError(f"<{node.tag}> in <TreeNodesModel> needs an ID", span)
        ports = []
        for p in node:
            if not isinstance(p.tag, str):
                continue
            direction = PORT_TAGS.get(p.tag)
            if direction is None:
                if p.tag in ("description", "metadata"):
                    continue
                raise RSSyntaxError(f"unknown element <{p.tag}> in the model of '{nid}' "
                                    "(expected input_port, output_port or inout_port)",
                                    _span(path, p, pos))
            name = p.attrib.get("name")
            if name is None:
                raise RSSyntaxError(f"a port of '{nid}' has no name", _span(path, p, pos))
            ports.append(PortModel(name, direction, p.attrib.get("type", ""),
                                   p.attrib.get("default")))
        out[nid] = NodeModel(nid, node.tag, tuple(ports), span)
    return out


def read_models(path: str, text: str) -> dict[str, NodeModel]:
    """The node models of a TreeNodesModel file (``--models``, as Nav2's
    ``nav2_tree_nodes.xml``): a ``<root>`` holding one ``<TreeNodesModel>``."""
    root, pos = _parse(path, text)
    found: dict[str, NodeModel] = {}
    if root.tag == "TreeNodesModel":
        return _models(path, root, pos)
    if root.tag != "root":
        raise RSSyntaxError(f"expected a <root> element, found <{root.tag}>",
                            _span(path, root, pos))
    for child in root:
        if isinstance(child.tag, str) and child.tag == "TreeNodesModel":
            found.update(_models(path, child, pos))
    return found
