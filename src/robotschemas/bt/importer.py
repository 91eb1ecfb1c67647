"""The front end: a BehaviorTree.CPP XML file in, the RS program text out.

:func:`import_tree` is registered for ``.xml`` files with
:func:`robotschemas.loader.register_front_end`, so every command and API function that
reads a program reads a tree too.  Its options (``rs ... --models --controls
--tick-ms --leaf-model``) are :data:`OPTION_NAMES`.

Examples
--------
>>> text = import_tree("t.xml", '''<root BTCPP_format="4">
...   <BehaviorTree ID="T"><Fallback><AlwaysFailure/><Found/></Fallback></BehaviorTree>
... </root>''', {})
>>> print(text.splitlines()[-1])
T = [T_L2_Fallback]
>>> "schema Found" in text
True
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from ..errors import RSError, RSSyntaxError, Span
from .library import Library, load_controls, nav2_controls
from .model import NodeModel
from .nodes import LEAF_MODELS, Mapper, Options
from .program import Program
from .xmlread import read_document, read_models

__all__ = ["OPTION_NAMES", "import_program", "import_tree", "options_from"]

#: the importer's options as the loader passes them on
OPTION_NAMES = ("models", "controls", "tick_ms", "leaf_model", "nav2")


def _read(path: str, what: str) -> str:
    try:
        return Path(path).read_text(encoding="utf-8")
    except FileNotFoundError:
        raise RSError(f"cannot read the {what} {path}: no such file") from None
    except (OSError, UnicodeDecodeError) as e:
        raise RSError(f"cannot read the {what} {path}: {e}") from None


def _paths(value: Any) -> list[str]:
    if value is None:
        return []
    if isinstance(value, str | Path):
        return [str(value)]
    return [str(v) for v in value]


def options_from(options: Mapping[str, Any]) -> Options:
    """The importer's :class:`Options` from the loader's mapping of options."""
    unknown = set(options) - set(OPTION_NAMES)
    if unknown:
        raise RSError(f"unknown importer option {sorted(unknown)[0]!r} (known: "
                      f"{', '.join(OPTION_NAMES)})")
    models: dict[str, NodeModel] = {}
    for path in _paths(options.get("models")):
        models.update(read_models(path, _read(path, "models file")))
    tick = float(options.get("tick_ms") or 100.0)
    if not tick > 0:
        raise RSError(f"--tick-ms must be positive, got {tick:g}")
    leaf_model: dict[str, str] = {}
    for spec in _leaf_specs(options.get("leaf_model")):
        key, sep, how = spec.partition("=")
        if not sep or how not in LEAF_MODELS or not key:
            raise RSError(f"bad --leaf-model {spec!r}: expected KIND=MODEL or NODE=MODEL "
                          f"(KIND: action, condition; MODEL: {', '.join(LEAF_MODELS)})")
        leaf_model[key.strip()] = how
    controls: dict[str, Library] = {}
    if options.get("nav2", True):
        controls.update(nav2_controls())
    for path in _paths(options.get("controls")):
        controls.update(load_controls(path, _read(path, "control library")))
    return Options(tick, models, leaf_model, controls)


def _leaf_specs(value: Any) -> Sequence[str]:
    if value is None:
        return []
    if isinstance(value, str):
        return [s for s in value.split(",") if s.strip()]
    return [s for v in value for s in str(v).split(",") if s.strip()]


def import_program(path: str, text: str, options: Mapping[str, Any] | None = None
                   ) -> Program:
    """The :class:`Program` of the tree file ``text`` (read from ``path``)."""
    opts = options_from(options or {})
    doc = read_document(path, text)
    if not doc.trees:
        raise RSSyntaxError("the file has no <BehaviorTree>", Span(path, 1, 1, 1, 2))
    return Mapper(doc, opts).map_all()


def import_tree(path: str, text: str, options: Mapping[str, Any]) -> str:
    """The RS program text of the BehaviorTree.CPP file ``text`` (the front end)."""
    prog = import_program(path, text, options)
    main = prog.main
    header = [f"// imported from {Path(path).name} (BehaviorTree.CPP XML) by rs bt import;",
              "// every tree node is a definition named TREE_LLINE_NODE (docs/bt.md)"]
    if main is not None:
        header.append(f"// main_tree_to_execute: {main}")
    for w in prog.warnings:
        header.append(f"// warning: {w}")
    return prog.text("\n".join(header))
