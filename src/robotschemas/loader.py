"""Loading programs: from a file or text to a checked model and the term to work on.

This is the one place where a command, or the API, turns what a user gave (a path, a
program's text, a definition name or a term written with ``-e``) into what the
engines consume: a checked :class:`~robotschemas.syntax.model.Model` and a term.  The
engines (``semantics/``, ``kernel/``) never call the parser themselves.

Other notations reach RS through *front ends*: a function registered for a file
suffix (``register_front_end(".xml", importer)``) turns the file into RS program text,
which is then parsed and checked like any ``.rs`` file.

Examples
--------
>>> prog = parse_text("port a, b\\nRelay = IN[a]<v> : OUT[b, v]")
>>> model, term = resolve_target(prog, "Relay", None)
>>> term.name, model.schemas["Relay"].kind
('Relay', 'defined')
>>> _, term = resolve_target(prog, None, "Relay ; NULL")
>>> type(term).__name__
'Compose'
"""

from __future__ import annotations

import difflib
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from .errors import RSError, RSStaticError
from .syntax import ast as A
from .syntax.check import CheckResult, check_program
from .syntax.parser import parse_program, parse_term

if TYPE_CHECKING:  # the engines are imported when a function here explores
    from .semantics.explore import Exploration

__all__ = [
    "FrontEnd",
    "Source",
    "check",
    "explore_definition",
    "explore_term",
    "front_end_for",
    "parse_text",
    "program_of",
    "read_source",
    "register_front_end",
    "resolve_target",
    "translate",
]

#: a front end: (path, the file's text, options) -> RS program text; it reports errors
#: in the file as :class:`~robotschemas.errors.RSSyntaxError` located in that file
FrontEnd = Callable[[str, str, Mapping[str, Any]], str]

_FRONT_ENDS: dict[str, FrontEnd] = {}


def register_front_end(suffix: str, importer: FrontEnd) -> None:
    """Make files ending in ``suffix`` (``".xml"``) readable through ``importer``."""
    _FRONT_ENDS[suffix.lower()] = importer


def front_end_for(path: str) -> FrontEnd | None:
    """The front end registered for ``path``'s suffix, if any."""
    return _FRONT_ENDS.get(Path(path).suffix.lower())


@dataclass(frozen=True)
class Source:
    """A program as read: its name (for diagnostics), the file's own text, the RS
    text (the same, unless a front end translated the file), and the parse."""

    name: str
    original: str
    text: str
    program: A.Program


def translate(path: str, text: str, options: Mapping[str, Any] | None = None) -> str:
    """The RS text of ``text`` read from ``path``: the text itself, or what the front
    end registered for the path's suffix makes of it."""
    importer = front_end_for(path)
    return text if importer is None else importer(path, text, options or {})


def read_source(path: str, text: str, options: Mapping[str, Any] | None = None) -> Source:
    """Parse ``text`` read from ``path`` (through its front end, if it has one)."""
    rs_text = translate(path, text, options)
    return Source(path, text, rs_text, parse_program(rs_text, path))


def parse_text(text: str, file: str = "<input>") -> A.Program:
    """Parse a program's text (the API's entry point for strings)."""
    return parse_program(text, file)


def check(program: A.Program) -> CheckResult:
    """The static check of ``program`` (see :mod:`robotschemas.syntax.check`)."""
    return check_program(program)


def resolve_target(program: A.Program, name: str | None, expr: str | None, *,
                   results: bool = False) -> tuple[Any, A.Term]:
    """The checked model of ``program`` and the term to work on: definition ``name``
    (which must take no parameters) or the text ``expr``.  With ``results``, a
    definition is instantiated with the results it declares (``Trip <d> = ...`` as
    ``Trip<d>``), so that they are reported; analysis leaves them out, as nothing
    outside the term reads them."""
    result = check_program(program)
    if not result.ok:
        raise RSStaticError(result.errors)
    model = result.model
    if expr is not None:
        term = parse_term(expr, "<-e>")
        wrapped = A.Program((*program.statements, A.Definition(A.Head("__term__"), term)))
        checked = check_program(wrapped)
        errors = [d for d in checked.errors if d.span.file == "<-e>" or d.span.line == 0]
        if errors:
            raise RSStaticError(errors)
        return checked.model, term
    if name is None:
        raise RSError("give a definition name or a term with -e")
    info = model.schemas.get(name)
    if info is None:
        raise RSError(_undefined(model, name))
    if info.params:
        example = f"{name}[{', '.join('1' for _ in info.params)}]"
        raise RSError(f"'{name}' takes parameters ({', '.join(info.params)}); "
                      f"explore an instance with -e '{example}'")
    return model, A.Instance(name, results=info.result_names if results else ())


def _undefined(model: Any, name: str) -> str:
    """What to say about a NAME on the command line that the file does not define: a
    "did you mean" among its definitions, like a wrong name in the source gets."""
    defs = model.definitions()
    message = f"'{name}' is not defined in this file"
    close = difflib.get_close_matches(name, list(model.schemas), n=1)
    if close:
        message += f"; did you mean '{close[0]}'?"
    if not defs:
        return message + " (it has no definitions)"
    shown = ", ".join(defs[:12]) + (f", ... ({len(defs)} in all)" if len(defs) > 12 else "")
    return f"{message} (definitions: {shown})"


def program_of(program: A.Program | str, file: str = "<input>") -> A.Program:
    """``program`` parsed if it is text."""
    return parse_program(program, file) if isinstance(program, str) else program


def explore_term(program: A.Program | str, expr: str, **options: Any) -> Exploration:
    """Explore the term ``expr`` in the context of ``program`` (text or parsed)."""
    from .semantics.compile import Compiler
    from .semantics.explore import explore

    model, term = resolve_target(program_of(program), None, expr)
    compiler = Compiler(model)
    return explore(compiler.term(term), model, compiler=compiler, **options)


def explore_definition(program: A.Program | str, name: str, **options: Any) -> Exploration:
    """Explore definition ``name`` of ``program`` (text or parsed)."""
    from .semantics.compile import Compiler
    from .semantics.explore import explore

    model, term = resolve_target(program_of(program), name, None)
    compiler = Compiler(model)
    return explore(compiler.term(term), model, compiler=compiler, **options)


def _behaviour_tree(path: str, text: str, options: Mapping[str, Any]) -> str:
    """BehaviorTree.CPP XML (``robotschemas.bt``), imported when first needed."""
    from .bt.importer import import_tree

    return import_tree(path, text, options)


register_front_end(".xml", _behaviour_tree)
