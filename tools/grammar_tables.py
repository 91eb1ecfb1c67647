"""Store the parse tables of grammar.lark (after an edit of the grammar).

Usage: ``python tools/grammar_tables.py`` (from the repository's root, in the project's
environment).  It writes ``src/robotschemas/syntax/grammar_tables.json``, which the
parser reads so that a parse needs neither lark nor its grammar analysis
(``syntax/_tables.py``); ``tests/syntax/test_tables.py`` fails until it is current.
"""

from __future__ import annotations

from robotschemas.syntax import _tables
from robotschemas.syntax.parser import _parser, grammar_text


def main() -> int:
    _tables.write(_tables.from_lark(_parser(), grammar_text()))
    print(f"wrote {_tables.TABLES_FILE}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
