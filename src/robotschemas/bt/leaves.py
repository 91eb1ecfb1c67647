"""Leaves: an element the importer does not know and that has no children (``docs/bt.md``).

A leaf is an instance of the basic schema named by its node ID; its ports are the
schema's parameters: the ports its model declares (``--models``), or, without a
models file, the attributes of all its occurrences.  Because those are known only
when the whole document is mapped, :func:`leaf` gives each occurrence a definition
without arguments and a :class:`LeafUse`; :func:`fill_arguments` fills them in at
the end (a port an occurrence does not give is the model's default, or ``""``).
"""

from __future__ import annotations

from dataclasses import dataclass

from .blocks import NodeMapper, Scope, define, err
from .model import Element
from .names import rs_literal, rs_name
from .program import LeafSchema, Program

__all__ = ["META", "LeafUse", "fill_arguments", "leaf"]

#: attributes every node may carry that are not ports
META = ("name", "_description", "_uid", "_fullpath")


@dataclass(frozen=True)
class LeafUse:
    """One occurrence of a leaf, its arguments still to fill in."""

    index: int  # of its definition in the program's ``defs``
    name: str  # the leaf's basic schema
    values: dict[str, str]  # parameter -> the attribute's text
    defaults: dict[str, str | None]  # port -> the model's default


def leaf(m: NodeMapper, el: Element, sc: Scope) -> tuple[str, LeafUse]:
    """The definition standing for the leaf ``el``, and its use to complete."""
    model = m.models.get(el.tag)
    category = (model.category if model else "") or el.category
    name = rs_name(el.tag)
    if name in m.doc.trees or name in (rs_name(t) for t in m.doc.trees):
        raise err(el, f"<{el.tag}> has the name of a tree: a subtree is written "
                  f"<SubTree ID=\"{el.tag}\"/>")
    ports = [p.name for p in model.ports] if model else []
    given = [k for k, _ in el.attrs if k not in META and not k.startswith("_")]
    if model is not None:
        unknown = [k for k in given if k not in ports]
        if unknown:
            raise err(el, f"<{el.tag}> has no port '{unknown[0]}' in its model "
                      f"(ports: {', '.join(ports) or 'none'})")
    schema = m.prog.leaves.get(name)
    if schema is None:
        how = _leaf_model(m.opts.leaf_model, el.tag, category)
        m.prog.reserve(name)
        schema = LeafSchema(name, [rs_name(p) for p in ports], category, how, el.span)
        m.prog.leaves[name] = schema
    for k in given:
        if rs_name(k) not in schema.params:
            if model is not None:
                raise err(el, f"<{el.tag}>: port '{k}' unknown")
            schema.params.append(rs_name(k))
    defaults = {p.name: p.default for p in model.ports} if model else {}
    values: dict[str, str] = {}
    for k, v in el.attrs:
        if k not in META and not k.startswith("_"):
            values[rs_name(k)] = sc.text(v)
            if values[rs_name(k)] != v or "{" in v:
                ref = values[rs_name(k)].strip()
                if ref.startswith("{") and ref.endswith("}"):
                    m.board.leaf_keys.add(ref[1:-1])
    made = define(m, el, sc, name)
    return made, LeafUse(len(m.prog.defs) - 1, name, values, defaults)


def fill_arguments(prog: Program, uses: list[LeafUse]) -> None:
    """Fill in the leaves' arguments, now that every leaf's parameters are known
    (a leaf's parameters are the ports of all its occurrences, without a model):
    a port an occurrence does not give is the model's default, or ``""``."""
    for use in uses:
        schema = prog.leaves[use.name]
        args = []
        for p in schema.params:
            value = use.values.get(p)
            if value is None:
                value = next((v for k, v in use.defaults.items() if rs_name(k) == p), None)
            args.append(f"{p} = {rs_literal(value or '')}")
        head, _, comment = prog.defs[use.index]
        prog.defs[use.index] = (head, f"{use.name}[{', '.join(args)}]" if args
                                else use.name, comment)


def _leaf_model(leaf_model: dict[str, str], tag: str, category: str) -> str:
    """The ``--leaf-model`` for a leaf: by its node ID, else by its kind."""
    lm = leaf_model
    return lm.get(tag) or lm.get(category.lower() if category else "action") \
        or lm.get("leaf") or "abstract"
