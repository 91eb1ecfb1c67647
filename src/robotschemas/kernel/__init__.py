"""The RS execution kernel: plans run for real, and every run matches the semantics."""

from __future__ import annotations

from ._python import EnvironmentContext as EnvironmentContext
from ._python import SchemaContext as SchemaContext
from ._trace import Trace as Trace
from .api import Abort as Abort
from .api import SchemaSet as SchemaSet
from .api import environment as environment
from .api import load_schemas as load_schemas
from .api import schema as schema
from .api import world as world
from .run import RunResult as RunResult
from .run import parse_input as parse_input
from .run import run as run
from .run import run_file as run_file

__all__ = [
    "Abort",
    "EnvironmentContext",
    "RunResult",
    "SchemaContext",
    "SchemaSet",
    "Trace",
    "environment",
    "load_schemas",
    "parse_input",
    "run",
    "run_file",
    "schema",
    "world",
]
