"""``rs bt import``: a BehaviorTree.CPP XML tree as an RS program (docs/bt.md)."""

from __future__ import annotations

import argparse
import sys
from typing import Any

from ..errors import RSSyntaxError
from .common import (
    CommandError,
    add_importer_options,
    files_read,
    importer_options,
    print_diagnostics,
    read_text,
)
from .files import Outputs

__all__ = ["register"]


def register(sub: Any) -> None:
    bt = sub.add_parser("bt", help="behaviour trees: import BehaviorTree.CPP XML as RS",
                        description="Behaviour trees (BehaviorTree.CPP XML, format 4 or 3). "
                        "Every other command takes a .xml tree directly.")
    inner = bt.add_subparsers(dest="bt_command", metavar="COMMAND",
                              parser_class=type(bt))
    p = inner.add_parser("import", help="write the RS program of a tree",
                         description="Write the RS program that the tree FILE.xml means: "
                         "one definition per <BehaviorTree ID>, one per tree node.")
    p.add_argument("file", help="a BehaviorTree.CPP XML file")
    p.add_argument("-o", dest="out", metavar="OUT.rs", help="write it here (default: stdout)")
    add_importer_options(p)
    p.set_defaults(handler=cmd_import)
    bt.set_defaults(handler=lambda args: _usage(bt))


def _usage(p: argparse.ArgumentParser) -> int:
    p.print_help(sys.stderr)
    return 2


def cmd_import(args: argparse.Namespace) -> int:
    from ..bt.importer import import_tree

    outputs = Outputs(files_read(args), {"-o": args.out})
    text = read_text(args.file)
    name = "<stdin>" if args.file == "-" else args.file
    try:
        rs = import_tree(name, text, importer_options(args))
    except RSSyntaxError as e:
        print_diagnostics([e.diagnostic], text, name)
        raise CommandError("", 2) from None
    if args.out:
        outputs.write_text("-o", rs)
        sys.stderr.write(f"wrote {args.out}\n")
    else:
        sys.stdout.write(rs)
    return 0
