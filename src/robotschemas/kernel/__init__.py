"""The RS execution kernel: plans run for real, and every run matches the semantics.

Write the plan in RS, its basic schemas in Python (:func:`schema`), run it in virtual
time (the default: time jumps to the next timer when nothing can run) or against the
wall clock, save the trace, draw it, and check that it is a behaviour of the plan's
semantics (:func:`conforms`).  See ``docs/kernel.md``.

Examples
--------
>>> r = run("port a, b\\nRelay = IN[a]<v> : OUT[b, v]", "Relay", inputs=["a=1@2"])
>>> r.status, r.time, r.outputs
('ok', 2.0, [{'port': 'b', 'value': 1, 'time': 2.0}])
>>> conforms("port a, b\\nRelay = IN[a]<v> : OUT[b, v]", "Relay", r.trace).conforms
True
"""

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
from .conform import Conformance as Conformance
from .conform import conforms as conforms
from .conform import trace_labels as trace_labels
from .run import RunResult as RunResult
from .run import parse_input as parse_input
from .run import run as run
from .run import run_file as run_file

__all__ = [
    "Abort",
    "Conformance",
    "EnvironmentContext",
    "RunResult",
    "SchemaContext",
    "SchemaSet",
    "Trace",
    "conforms",
    "environment",
    "load_schemas",
    "parse_input",
    "run",
    "run_file",
    "schema",
    "trace_labels",
    "world",
]
