"""The LALR(1) tables of ``grammar.lark``, stored, so that a parse needs neither lark
nor its grammar analysis (which takes longer than checking a small file).

lark builds the tables from ``grammar.lark``; :func:`from_lark` takes from the built
parser exactly what the fast driver (``_fast.py``) uses: the terminals (their regular
expressions in lark's order of precedence, and the keywords that lark lexes with a name
terminal and then retypes), the parse table, and for every rule how lark shapes the
children it passes to the builder (a ``?rule`` with one child is that child; a child
that is an inlined ``__x_star_n`` rule is spliced in).  ``grammar_tables.json`` stores
them with a checksum of the grammar text; :func:`load` gives them back only if the
grammar has not changed since, else None (the parser then builds them with lark, as
before, and is only slower).  ``python tools/grammar_tables.py`` rewrites the file; a
test checks that it is current and that both drivers build the same trees.
"""

from __future__ import annotations

import json
import zlib
from pathlib import Path
from typing import Any

__all__ = ["TABLES_FILE", "Tables", "checksum", "from_lark", "load", "write"]

TABLES_FILE = Path(__file__).with_name("grammar_tables.json")

#: the stored tables: see :func:`from_lark` for the keys
Tables = dict[str, Any]


def checksum(grammar: str) -> str:
    """A checksum of the grammar's text (CRC-32 and length: it detects edits)."""
    data = grammar.encode("utf-8")
    return f"{zlib.crc32(data):08x}-{len(data)}"


def from_lark(lark_obj: Any, grammar: str) -> Tables:
    """The tables of the lark parser ``lark_obj`` (built from ``grammar``).

    Keys: ``grammar`` (its checksum), ``terminals`` ([name, regex] in the order a
    master regex tries them), ``retype`` (name terminal -> {keyword text: terminal}),
    ``ignore`` (terminals skipped, comments among them), ``start`` and ``end`` (start
    symbol -> state), ``states`` (one {terminal or rule: [1, next state] or
    [0, rule index]} per state) and ``rules`` ([size, origin, builder method, expand a
    single child, indices of children to splice] per rule).
    """
    from lark.lexer import PatternStr
    from lark.parsers.lalr_analysis import Shift

    terms = list(lark_obj.terminals)
    priority = {t.name: int(t.priority) for t in terms}
    name_re = {t.name: t.pattern.to_regexp() for t in terms
               if not isinstance(t.pattern, PatternStr)}
    import re

    compiled = {n: re.compile(rx) for n, rx in name_re.items()}
    retype: dict[str, dict[str, str]] = {}
    main = []
    for t in terms:
        if isinstance(t.pattern, PatternStr):
            # a string terminal that a regex terminal also matches in full is a keyword:
            # lark lexes it with the regex terminal and retypes the match; do the same
            host = next((n for n, rx in compiled.items()
                         if rx.fullmatch(t.pattern.value) and priority[n] == t.priority), None)
            if host is not None:
                retype.setdefault(host, {})[t.pattern.value] = t.name
                continue
        main.append(t)
    main.sort(key=lambda x: (-x.priority, -x.pattern.max_width, -len(x.pattern.value),
                             x.name))
    parser = lark_obj.parser.parser.parser  # lark's LALR _Parser
    table = parser.parse_table
    rules: list[list[Any]] = []
    rule_index: dict[Any, int] = {}
    states: list[dict[str, list[int]]] = [{} for _ in range(len(table.states))]
    for state, row in table.states.items():
        for key, (action, arg) in row.items():
            if action is Shift:
                states[state][str(key)] = [1, arg]
                continue
            if arg not in rule_index:
                rule_index[arg] = len(rules)
                name = arg.alias or arg.options.template_source or arg.origin.name
                splice = [i for i, sym in enumerate(arg.expansion)
                          if not sym.is_term and sym.name.startswith("_")]
                rules.append([len(arg.expansion), str(arg.origin.name), str(name),
                              bool(arg.options.expand1 and not arg.alias), splice])
            states[state][str(key)] = [0, rule_index[arg]]
    return _canonical({
        "grammar": checksum(grammar),
        "terminals": [[t.name, t.pattern.to_regexp()] for t in main],
        "retype": retype,
        "ignore": sorted(lark_obj.ignore_tokens),
        "start": dict(table.start_states),
        "end": dict(table.end_states),
        "states": states,
        "rules": rules,
    })


def _canonical(tables: Tables) -> Tables:
    """The same tables with rules and states numbered in a fixed order (lark's numbering
    depends on hash seeds, and the stored file should change only with the grammar):
    rules sorted (those that reduce alike merged), states by a breadth-first walk from
    the start states in name order, following each state's keys in sorted order."""
    rules = tables["rules"]
    # rules that reduce alike (size, origin, callback, shape) are one entry
    distinct = sorted({repr(r): r for r in rules}.items())
    index = {key: i for i, (key, _) in enumerate(distinct)}
    new_rule = {old: index[repr(r)] for old, r in enumerate(rules)}
    states = tables["states"]
    new_state: dict[int, int] = {}
    queue = [tables["start"][k] for k in sorted(tables["start"])]
    for s in queue:
        new_state.setdefault(s, len(new_state))
    walk = list(new_state)
    i = 0
    while i < len(walk):
        row = states[walk[i]]
        i += 1
        for key in sorted(row):
            shift, arg = row[key]
            if shift and arg not in new_state:
                new_state[arg] = len(new_state)
                walk.append(arg)
    for s in range(len(states)):  # states reached only by a goto (none in LALR)
        if s not in new_state:
            new_state[s] = len(new_state)
            walk.append(s)
    out_states = [{key: [shift, new_state[arg] if shift else new_rule[arg]]
                   for key, (shift, arg) in sorted(states[old].items())} for old in walk]
    return {**tables,
            "rules": [r for _, r in distinct],
            "states": out_states,
            "start": {k: new_state[v] for k, v in tables["start"].items()},
            "end": {k: new_state[v] for k, v in tables["end"].items()}}


def load(grammar: str) -> Tables | None:
    """The stored tables, if they were made from ``grammar``; otherwise None."""
    try:
        with open(TABLES_FILE, encoding="utf-8") as f:
            data: Tables = json.load(f)
    except (OSError, ValueError):
        return None
    return data if data.get("grammar") == checksum(grammar) else None


def write(tables: Tables, path: Path = TABLES_FILE) -> None:
    """Store ``tables`` (compact JSON, one state per line so that diffs stay readable)."""
    head = {k: v for k, v in tables.items() if k != "states"}
    lines = [json.dumps(s, separators=(",", ":"), sort_keys=True) for s in tables["states"]]
    text = json.dumps(head, separators=(",", ":"), sort_keys=True)
    text = text[:-1] + ',"states":[\n' + ",\n".join(lines) + "\n]}\n"
    path.write_text(text, encoding="utf-8")
