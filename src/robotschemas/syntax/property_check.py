"""Static checks of ``property`` declarations: the plan exists and takes no parameters,
no property is declared twice, and the formula parses.

The formula's language belongs to ``robotschemas.verify`` (its own grammar); this
module asks that package's parser, imported when a program has properties, so the
syntax package does not depend on the checker otherwise.

Examples
--------
>>> from .parser import parse_program
>>> from .model import build_model
>>> prog = parse_program("T = NULL\\nproperty P = T |= eventually @ok\\n"
...                      "property Q = U |= always", "f.rs")
>>> for d in check_properties(prog, build_model(prog)[0]):
...     print(d.span, d.message)
f.rs:3:1 property 'Q': 'U' is not a definition of this program
f.rs:3:25 unexpected end of the formula; expected one of a formula, a bound [<=N]
"""

from __future__ import annotations

from ..errors import Diagnostic, RSSyntaxError
from . import ast as A
from .model import Model

__all__ = ["check_properties"]


def check_properties(program: A.Program, model: Model) -> list[Diagnostic]:
    """Diagnostics for every property declaration of ``program`` (module doc)."""
    out: list[Diagnostic] = []
    seen: dict[str, A.PropertyDecl] = {}
    for stmt in program.statements:
        if not isinstance(stmt, A.PropertyDecl):
            continue
        first = seen.get(stmt.name)
        if first is not None:
            out.append(Diagnostic("error", f"duplicate property '{stmt.name}' (first "
                                  f"declared at line {first.span.line})", stmt.span))
        else:
            seen[stmt.name] = stmt
        info = model.schemas.get(stmt.plan)
        if info is None:
            out.append(Diagnostic("error", f"property '{stmt.name}': '{stmt.plan}' is not "
                                  "a definition of this program", stmt.span))
        elif info.params:
            out.append(Diagnostic(
                "error", f"property '{stmt.name}': '{stmt.plan}' takes parameters "
                f"({', '.join(info.params)}); define a plan without them, e.g. "
                f"'{stmt.plan}1 = {stmt.plan}[{', '.join('1' for _ in info.params)}]'",
                stmt.span))
        out.extend(_formula_errors(stmt))
    return out


def _formula_errors(stmt: A.PropertyDecl) -> list[Diagnostic]:
    from ..verify.parse import parse_ltl, parse_mu  # the property language (module doc)

    where = stmt.formula_span
    parse = parse_mu if stmt.logic == "mu" else parse_ltl
    try:
        parse(stmt.formula, where.file, where.line, where.col)
    except RSSyntaxError as e:
        return [e.diagnostic]
    return []
