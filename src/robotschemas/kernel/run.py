"""Run an RS plan: :func:`run` (from text or a parsed program) and :func:`run_file`.

Examples
--------
>>> r = run("port a, b", term="IN[a]<v> : OUT[b, v + 1]", inputs=["a=2@3"])
>>> r.status, r.time, r.bindings, r.outputs
('ok', 3.0, {'v': 2}, [{'port': 'b', 'value': 3, 'time': 3.0}])
>>> run("T = DELAY[1] ; DELAY[2] ; ABORT", "T").to_json()["status"]
'abort'
"""

from __future__ import annotations

import hashlib
import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from types import ModuleType
from typing import Any

from ..errors import RSError, RSSyntaxError
from ..expressions import Value, evaluate, format_value
from ..loader import read_source, resolve_target
from ..syntax import ast as A
from ..syntax.parser import parse_expr
from ..syntax.printer import format_term
from ._kernel import Kernel
from ._plan import compile_plan
from ._trace import Trace
from .api import SchemaSet, load_schemas

__all__ = ["RunResult", "parse_input", "replay_inputs", "run", "run_file"]

Schemas = SchemaSet | str | Path | ModuleType | Iterable[object] | None


@dataclass
class RunResult:
    """What a run did: its status, end time, bindings, outputs and full trace."""

    status: str  # ok | abort | stuck | running
    time: float
    bindings: dict[str, Value]
    trace: Trace
    outputs: list[dict[str, Any]]
    waiting: list[dict[str, Any]] = field(default_factory=list)
    errors: list[dict[str, Any]] = field(default_factory=list)
    reason: str = ""
    seed: int = 0
    warnings: list[str] = field(default_factory=list)
    tasks_created: int = 0
    tasks_alive: int = 0
    world: Any = None  # the run's simulated world (see robotschemas.kernel.world)
    task_ends: dict[str, float] = field(default_factory=dict)  # task -> when it finished
    #: tasks that ignored their cancellation and outlived the run's grace period
    left_behind: list[str] = field(default_factory=list)
    #: tasks a schema started (not the kernel) that were still running at the end
    stray_tasks: list[str] = field(default_factory=list)

    @property
    def events(self) -> int:
        return len(self.trace)

    def to_json(self) -> dict[str, Any]:
        """The ``rs run --json`` object."""
        return {
            "status": self.status,
            "time": self.time,
            "bindings": dict(self.bindings),
            "events": self.events,
            "outputs": list(self.outputs),
            "seed": self.seed,
            "reason": self.reason,
            "waiting": list(self.waiting),
            "errors": list(self.errors),
            "left_behind": list(self.left_behind),
            "stray_tasks": list(self.stray_tasks),
        }


def _declared_domains(prog: A.Program) -> set[str]:
    """The ports whose ``port`` declaration gives a value domain."""
    return {spec.name for st in prog.statements if isinstance(st, A.PortDecl)
            for spec in st.specs if spec.domain is not None}


def parse_input(text: str, constants: Mapping[str, Value] | None = None
                ) -> tuple[str, Value, float]:
    """``"PORT=VALUE@TIME"`` (``@TIME`` optional: 0) as ``(port, value, time)``.

    VALUE is an RS expression (``3``, ``2.5``, ``true``, ``"text"``, ``red``); a bare word
    that is not a constant is taken as a string.  TIME is a finite number >= 0
    (``inf``, ``nan`` and ``1e400`` are refused).

    >>> parse_input("s=1.5@2"), parse_input("b=true"), parse_input('m="cup"@0.5')
    (('s', 1.5, 2.0), ('b', True, 0.0), ('m', 'cup', 0.5))
    """
    port, eq, rest = text.partition("=")
    port = port.strip()
    if not eq or not port.isidentifier():
        raise RSError(f"bad input {text!r}: expected PORT=VALUE@TIME, e.g. s=1.5@2")
    value_text, at, time_text = rest.rpartition("@") if "@" in rest else (rest, "", "")
    value_text = value_text.strip()
    try:
        t = float(time_text) if at else 0.0
    except ValueError:
        raise RSError(f"bad input {text!r}: the time {time_text!r} is not a number") \
            from None
    if not math.isfinite(t):
        raise RSError(f"bad input {text!r}: the time must be a finite number, not "
                      f"{time_text.strip()!r}")
    if t < 0:
        raise RSError(f"bad input {text!r}: the time must not be negative")
    try:
        expr = parse_expr(value_text, "<input>")
    except RSSyntaxError as e:
        raise RSError(f"bad input {text!r}: {value_text!r} is not a value ({e.message})") \
            from None
    if isinstance(expr, A.Var) and expr.name not in (constants or {}) \
            and expr.name not in ("pi", "e"):
        return port, expr.name, t
    try:
        value = evaluate(expr, constants or {})
    except RSError as e:
        raise RSError(f"bad input {text!r}: {e}") from None
    return port, value, t


def replay_inputs(trace: Trace) -> list[tuple[str, Value, float]]:
    """The environment's writes recorded in ``trace`` (its ``input`` events, each at its
    time), as the scripted ``inputs`` of :func:`run`: ``rs run --replay F.json``.

    >>> t = Trace({}, events=[{"kind": "input", "t": 2, "port": "a", "value": 1},
    ...                       {"kind": "output", "t": 2, "port": "b", "value": 1}])
    >>> replay_inputs(t)
    [('a', 1, 2.0)]
    """
    out: list[tuple[str, Value, float]] = []
    for e in trace.events():
        if e["kind"] == "input":
            port, value = e.get("port"), e.get("value")
            if not isinstance(port, str) or not isinstance(value, int | float | str | bool):
                raise RSError(f"malformed input event in the trace: {e}")
            out.append((port, value, float(e["t"])))
    return out


def run(program: str | A.Program, name: str | None = None, *, term: str | None = None,
        schemas: Schemas = None, seed: int = 0, until: float | None = None,
        realtime: bool = False, time_scale: float = 1.0,
        inputs: Sequence[str | tuple[str, Value, float]] = (), ran_mean: float = 1.0,
        max_instant_steps: int = 5_000_000, max_events: int | None = None,
        file: str | None = None, source: str | None = None,
        observer: Any = None, options: Mapping[str, Any] | None = None) -> RunResult:
    """Run definition ``name`` (or the term text ``term``) of ``program``.

    ``schemas``: the Python side (a :class:`SchemaSet`, a path to a ``.py`` file, a
    module, or an iterable of schemas/environments/worlds).  Virtual time by default;
    ``realtime`` runs on the wall clock, ``time_scale`` seconds per unit.  ``inputs`` are
    scripted environment writes (``"PORT=VALUE@TIME"`` or tuples).  ``until`` stops the
    run at that time (status ``running`` if it has not ended).  ``seed`` makes the run
    reproducible: it drives RAN, automaton choices and ``ctx.random``.  ``observer``
    (``start(kernel)``/``stop()``) watches the run, e.g. the live terminal view.
    Text read from a ``file`` of another notation (a ``.xml`` behaviour tree) goes
    through that notation's front end, with ``options``.
    """
    if (name is None) == (term is None):
        raise RSError("give either a definition name or a term")
    _check_number("the time scale", time_scale, positive=True)
    _check_number("the mean delay of RAN", ran_mean)
    if until is not None:
        _check_number("the stop time (until)", until)
    text = program if isinstance(program, str) else source
    prog = read_source(file or "<input>", program, options).program \
        if isinstance(program, str) else program
    model, target = resolve_target(prog, name, term, results=True)
    sset = _schema_set(schemas)
    plan = compile_plan(model, target, sset.schemas)
    scripted = []
    for item in inputs:
        port, value, t = parse_input(item, model.enum_constants) if isinstance(item, str) \
            else item
        _check_number(f"the time of input {port!r}", t)
        if isinstance(value, float) and not math.isfinite(value):
            raise RSError(f"input {port}={value}: the value must be a finite number")
        if port not in plan.ins:
            have = ", ".join(plan.ins) or "none"
            kind = "an output" if port in plan.outs else "not a port"
            raise RSError(f"input {port!r} is {kind} of {name or 'the term'} (top-level "
                          f"inputs: {have})")
        declared = model.port_domains.get(port) if port in _declared_domains(prog) else None
        if declared is not None and value not in declared:
            shown = ", ".join(format_value(v) for v in declared[:12])
            raise RSError(f"input {port}={format_value(value)}: the value is not in the "
                          f"domain of port {port!r} ({shown})")
        scripted.append((port, value, t))
    k = Kernel(plan, sset, seed=seed, until=until, realtime=realtime, time_scale=time_scale,
               inputs=scripted, ran_mean=ran_mean, max_instant_steps=max_instant_steps,
               max_events=max_events)
    if observer is not None:
        observer.start(k)
    try:
        k.run()
    finally:
        if observer is not None:
            observer.stop()
    header: dict[str, Any] = {
        "program": file or prog.file,
        "definition": name,
        "term": term if term is not None else format_term(target),
        "source_sha256": hashlib.sha256(text.encode()).hexdigest() if text else None,
        "seed": seed,
        "clock": "realtime" if realtime else "virtual",
        "time_scale": time_scale if realtime else None,
        "until": until,
        "inputs": [f"{p}={v!r}@{t:g}" for p, v, t in scripted],
        "status": k.status,
        "reason": k.reason,
        "time": k.end_time,
        "bindings": dict(k.final_binds),
        "ins": list(plan.ins),
        "outs": list(plan.outs),
        "sites": plan.sites,
        "waiting": k.waiting,
    }
    trace = Trace(header, flat=k.trace)
    return RunResult(
        status=k.status, time=k.end_time, bindings=dict(k.final_binds), trace=trace,
        outputs=[{"port": p, "value": v, "time": t} for p, v, t in k.outputs],
        waiting=k.waiting,
        errors=[{"id": i, "message": m} for i, m in k.errors],
        reason=k.reason, seed=seed, warnings=list(plan.warnings),
        tasks_created=k.tasks_created, tasks_alive=len(k.live_tasks), world=k.world,
        task_ends=dict(k.task_ends), left_behind=list(k.left_behind),
        stray_tasks=list(k.stray_tasks))


def run_file(path: str | Path, name: str | None = None, **options: Any) -> RunResult:
    """:func:`run` on the file at ``path`` (``schemas=`` may be a path too; a ``.xml``
    behaviour tree is imported, with the importer's ``options=``)."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except OSError as e:
        raise RSError(f"cannot read {path}: {e.strerror}") from None
    return run(text, name, file=str(path), **options)


def _check_number(what: str, value: float, positive: bool = False) -> None:
    """Refuse a number that is not finite, negative, or (``positive``) zero."""
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise RSError(f"{what} must be a number, not {type(value).__name__}")
    if not math.isfinite(value):
        raise RSError(f"{what} must be a finite number, not {value}")
    if value < 0 or (positive and value == 0):
        raise RSError(f"{what} must be {'positive' if positive else 'at least 0'}, "
                      f"not {value:g}")


def _schema_set(schemas: Schemas) -> SchemaSet:
    if schemas is None:
        return SchemaSet()
    if isinstance(schemas, SchemaSet):
        return schemas
    return load_schemas(schemas)
