"""Basic schemas in Python: declare them with :func:`schema`, drive a run's inputs with
:func:`environment`, give the run a simulated world with :func:`world`.

A basic schema is an ``async`` function.  The decorator declares the schema's name,
parameters, ports and results in the RS notation of a ``schema`` declaration (the same
text as in the ``.rs`` file, which the kernel checks against it)::

    from robotschemas.kernel import Abort, schema

    @schema("Jset(s, x)(u)")
    async def jset(ctx):
        target = await ctx.read("s")          # wait for a set-point
        while True:
            x = await ctx.read("x")           # the joint's position
            await ctx.write("u", 2.0 * (target - x))

    @schema("Dial <v: 0..9>")
    async def dial(ctx):
        while True:
            ctx.results["v"] = ctx.world.knob  # results survive a kill
            await ctx.sleep(0.5)

    @schema("Locate[m] <si>")
    async def locate(ctx, m):                  # parameters arrive by name
        found = ctx.world.find(m)
        if found is None:
            raise Abort(f"no {m} in view")     # ends the instance with abort
        await ctx.sleep(1)
        return {"si": found}                   # a mapping sets results

A class works too: ``@schema("Counter()(n)")`` on a class whose ``async def
run(self, ctx, ...)`` does the work; every schema instance gets a fresh object, so its
attributes are that instance's state.

Returning ends the instance ok; raising :class:`Abort` ends it abort; any other
exception ends it abort *and* is recorded, with its traceback, as an error of the run
(the kernel goes on).  When the instance is killed (``P ## Q`` killing Q, ...) the
function receives ``asyncio.CancelledError`` at its current ``await``; ``finally``
blocks run, but no port can be used any more.  The ``ctx`` methods are documented on
:class:`~robotschemas.kernel._python.SchemaContext`.

Examples
--------
>>> @schema("Grasp[i] <ok_>")
... async def grasp(ctx, i):
...     return {"ok_": True}
>>> grasp.name, grasp.params, grasp.results
('Grasp', ('i',), ('ok_',))
>>> @schema
... async def Light(ctx):
...     pass
>>> Light.name, Light.ins, Light.outs
('Light', (), ())
"""

from __future__ import annotations

import contextlib
import dataclasses
import functools
import importlib.util
import inspect
import itertools
import random
import sys
import traceback
from collections.abc import Awaitable, Callable, Iterable
from dataclasses import dataclass, field
from pathlib import Path
from types import ModuleType
from typing import Any, overload

from ..errors import RSError, RSSyntaxError
from ..syntax import ast as A
from ..syntax.model import SchemaInfo

__all__ = ["Abort", "EnvironmentImpl", "SchemaImpl", "SchemaSet", "WorldFactory",
           "environment", "load_schemas", "schema", "world"]

SchemaFn = Callable[..., Awaitable[Any]]


class Abort(Exception):
    """Raise inside a schema to end its instance with status abort (no error)."""


@dataclass(frozen=True, eq=False)
class SchemaImpl:
    """A basic schema implemented in Python (made by :func:`schema`)."""

    name: str
    params: tuple[str, ...]
    ins: tuple[str, ...]
    outs: tuple[str, ...]
    results: tuple[str, ...]
    fn: SchemaFn
    where: str = "<python>"

    def signature(self) -> str:
        """The declaration in RS notation, e.g. ``Jset(s, x)(u)``."""
        text = self.name
        if self.params:
            text += f"[{', '.join(self.params)}]"
        if self.ins or self.outs:
            text += f"({', '.join(self.ins)})({', '.join(self.outs)})"
        if self.results:
            text += f" <{', '.join(self.results)}>"
        return text

    def mismatch(self, info: SchemaInfo) -> str | None:
        """Why this implementation does not fit the RS declaration ``info`` (or None)."""
        mine = (self.params, self.ins, self.outs, self.results)
        theirs = (info.params, info.ins, info.outs, info.result_names)
        if mine == theirs:
            return None
        what = [w for w, a, b in zip(("parameters", "input ports", "output ports",
                                      "results"), mine, theirs, strict=True) if a != b]
        return (f"the Python schema '{self.signature()}' ({self.where}) does not match the "
                f"declaration of '{info.name}': its {' and '.join(what)} differ")


@dataclass(frozen=True, eq=False)
class EnvironmentImpl:
    """A Python environment of a run (made by :func:`environment`)."""

    fn: Callable[[Any], Awaitable[Any]]
    name: str
    where: str = "<python>"


@dataclass(frozen=True, eq=False)
class WorldFactory:
    """Makes the simulated world of a run from the run's random generator."""

    fn: Callable[[random.Random], Any]
    where: str = "<python>"


def _where(fn: Callable[..., Any]) -> str:
    try:
        file = inspect.getsourcefile(fn) or "<python>"
        line = inspect.getsourcelines(fn)[1]
    except (OSError, TypeError):
        return "<python>"
    return f"{Path(file).name}:{line}"


def _parse_signature(text: str) -> A.Head:
    from ..syntax.parser import parse_program

    try:
        prog = parse_program(f"schema {text}", "<schema>")
    except RSSyntaxError as e:
        raise ValueError(f"bad schema signature {text!r}: {e.message}") from None
    stmts = prog.statements
    if len(stmts) != 1 or not isinstance(stmts[0], A.SchemaDecl):
        raise ValueError(f"bad schema signature {text!r}: expected e.g. 'Jset(s, x)(u)'")
    return stmts[0].head


@overload
def schema(signature: SchemaFn, /) -> SchemaImpl: ...


@overload
def schema(signature: str | None = None, /, *, name: str | None = None,
           params: Iterable[str] = (), inputs: Iterable[str] = (),
           outputs: Iterable[str] = (), results: Iterable[str] = ()
           ) -> Callable[[SchemaFn], SchemaImpl]: ...


def schema(signature: str | SchemaFn | None = None, /, *, name: str | None = None,
           params: Iterable[str] = (), inputs: Iterable[str] = (),
           outputs: Iterable[str] = (), results: Iterable[str] = ()
           ) -> SchemaImpl | Callable[[SchemaFn], SchemaImpl]:
    """Declare an async function as the implementation of a basic schema.

    Give the declaration as RS text (``"Jpos[i]()(x)"``, ``"Button <t>"``), or by
    keywords (``name=``, ``params=``, ``inputs=``, ``outputs=``, ``results=``), or
    nothing (a schema named after the function, with no ports).  The function is called
    as ``fn(ctx, **params)``.
    """
    if callable(signature):
        return schema()(signature)
    head = _parse_signature(signature) if signature is not None else None

    def wrap(fn: SchemaFn) -> SchemaImpl:
        if inspect.isclass(fn):
            return _wrap_class(fn, wrap)
        if not inspect.iscoroutinefunction(fn):
            raise TypeError(f"schema {getattr(fn, '__name__', fn)!r} must be an async "
                            "function ('async def') or a class with one ('async def run')")
        if head is not None:
            decl = (head.name, head.param_names, tuple(head.ins or ()),
                    tuple(head.outs or ()), head.result_names)
        else:
            decl = (name or fn.__name__, tuple(params), tuple(inputs), tuple(outputs),
                    tuple(results))
        impl = SchemaImpl(*decl, fn=fn, where=_where(fn))
        _check_callable(fn, impl)
        return impl

    return wrap


def _wrap_class(cls: type, wrap: Callable[[SchemaFn], SchemaImpl]) -> SchemaImpl:
    """A class whose ``async def run(self, ctx, **params)`` implements the schema: every
    schema instance gets a fresh object (``cls()``), so its attributes are the
    instance's own state."""
    method = getattr(cls, "run", None)
    if method is None or not inspect.iscoroutinefunction(method):
        raise TypeError(f"schema class {cls.__name__!r} needs a method 'async def "
                        "run(self, ctx, ...)'")

    async def run(ctx: Any, **params: Any) -> Any:
        return await cls().run(ctx, **params)

    run.__name__ = cls.__name__
    run.__signature__ = inspect.signature(functools.partial(method, None))  # type: ignore[attr-defined]
    impl = wrap(run)
    return dataclasses.replace(impl, where=_where(cls))


def _check_callable(fn: SchemaFn, impl: SchemaImpl) -> None:
    sig = inspect.signature(fn)
    ps = list(sig.parameters.values())
    if not ps or ps[0].kind not in (ps[0].POSITIONAL_ONLY, ps[0].POSITIONAL_OR_KEYWORD):
        raise TypeError(f"schema {impl.name}: the function must take the context as its "
                        "first argument")
    kwargs = any(p.kind == p.VAR_KEYWORD for p in ps)
    names = {p.name for p in ps[1:]}
    missing = [p for p in impl.params if p not in names]
    if missing and not kwargs:
        raise TypeError(f"schema {impl.name}: the function takes no argument named "
                        f"{missing[0]!r} (parameters arrive by name)")


def environment(fn: Callable[[Any], Awaitable[Any]]) -> EnvironmentImpl:
    """Declare an async function ``fn(env)`` that drives the run's top-level inputs
    (``await env.write(port, value)``) and may follow its outputs
    (``await env.read(port)``); see :class:`~robotschemas.kernel._python.EnvironmentContext`.
    """
    if not inspect.iscoroutinefunction(fn):
        raise TypeError("an environment must be an async function ('async def')")
    return EnvironmentImpl(fn, getattr(fn, "__name__", "environment"), _where(fn))


def world(fn: Callable[[random.Random], Any]) -> WorldFactory:
    """Declare the function that makes a run's simulated world; it is called once per
    run with a :class:`random.Random` seeded from the run's seed, and its result is
    ``ctx.world`` in every schema and ``env.world`` in the environment."""
    return WorldFactory(fn, _where(fn))


@dataclass
class SchemaSet:
    """The Python side of a run: schema implementations, environments, a world."""

    schemas: dict[str, SchemaImpl] = field(default_factory=dict)
    environments: list[EnvironmentImpl] = field(default_factory=list)
    world: WorldFactory | None = None
    sources: list[str] = field(default_factory=list)

    def add(self, obj: object) -> None:
        if isinstance(obj, SchemaImpl):
            prev = self.schemas.get(obj.name)
            if prev is not None and prev is not obj:
                raise RSError(f"schema '{obj.name}' is implemented twice ({prev.where} and "
                              f"{obj.where})")
            self.schemas[obj.name] = obj
        elif isinstance(obj, EnvironmentImpl):
            if obj not in self.environments:
                self.environments.append(obj)
        elif isinstance(obj, WorldFactory):
            if self.world is not None and self.world is not obj:
                raise RSError(f"two worlds are given ({self.world.where} and {obj.where})")
            self.world = obj
        else:
            raise TypeError(f"not a schema, environment or world: {obj!r}")

    def update(self, other: SchemaSet) -> None:
        for s in other.schemas.values():
            self.add(s)
        for e in other.environments:
            self.add(e)
        if other.world is not None:
            self.add(other.world)
        self.sources.extend(other.sources)


_counter = itertools.count()


def load_schemas(source: str | Path | ModuleType | Iterable[object]) -> SchemaSet:
    """Collect the schemas, environments and world of a module (a path to a ``.py``
    file, or an imported module) or of an iterable of them.

    A path is imported, so loading it **runs its code**: load only files you trust.  The
    file may import modules from its own folder, which is put at the *end* of
    ``sys.path`` while it loads, so that modules there never shadow the standard
    library, the installed packages or robotschemas (a ``random.py`` beside it is not
    what ``import random`` finds).

    Raises :class:`~robotschemas.errors.RSError` with one line (never a traceback) when
    the file cannot be loaded.
    """
    out = SchemaSet()
    if isinstance(source, ModuleType):
        module = source
        out.sources.append(getattr(module, "__file__", None) or module.__name__)
    elif isinstance(source, str | Path):
        module = _import_file(Path(source))
        out.sources.append(str(source))
    else:
        for obj in source:  # type: ignore[union-attr]
            out.add(obj)
        return out
    for value in vars(module).values():
        if isinstance(value, SchemaImpl | EnvironmentImpl | WorldFactory):
            out.add(value)
    return out


def _import_file(path: Path) -> ModuleType:
    if not path.is_file():
        raise RSError(f"cannot load schemas from {path}: no such file")
    name = f"_rs_schemas_{path.stem}_{next(_counter)}"
    spec = importlib.util.spec_from_file_location(name, path)
    if spec is None or spec.loader is None:
        raise RSError(f"cannot load schemas from {path}: not a Python file")
    module = importlib.util.module_from_spec(spec)
    folder = str(path.resolve().parent)
    # the file may import modules beside it, but its folder comes last on the path: a
    # `random.py` or `robotschemas.py` there never shadows the standard library, the
    # installed packages or robotschemas itself
    added = folder not in sys.path
    if added:
        sys.path.append(folder)
    sys.modules[name] = module
    try:
        spec.loader.exec_module(module)
    except SyntaxError as e:
        raise RSError(f"cannot load schemas from {path}: {e.msg} (line {e.lineno})") \
            from None
    except Exception as e:
        frames = [f for f in traceback.extract_tb(e.__traceback__)
                  if Path(f.filename).resolve() == path.resolve()]
        line = f" (line {frames[-1].lineno})" if frames else ""
        raise RSError(f"cannot load schemas from {path}: {type(e).__name__}: {e}{line}") \
            from None
    finally:
        sys.modules.pop(name, None)
        if added:
            with contextlib.suppress(ValueError):
                sys.path.remove(folder)
    return module
