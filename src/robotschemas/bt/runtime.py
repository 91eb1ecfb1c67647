"""Leaves of behaviour trees in Python, for ``rs run tree.xml ... --schemas leaves.py``.

A leaf of an imported tree is a basic schema named by its node ID, whose parameters
are the node's ports (their XML values: ``"{goal}"`` for a blackboard entry, a literal
otherwise).  :func:`leaf` declares its implementation without spelling the parameters
out (they depend on the tree and the models file)::

    from robotschemas.bt.runtime import leaf, get_input, set_output
    from robotschemas.kernel import Abort

    @leaf("MoveBase")
    async def move_base(ctx, **ports):
        goal = get_input(ctx, "goal")          # "{goal}" -> the blackboard entry
        await ctx.sleep(3)                     # RUNNING for three ticks
        if goal is None:
            raise Abort("no goal")             # FAILURE
        set_output(ctx, "reached", goal)       # SUCCESS

The run-time blackboard of the leaves is ``ctx.world.blackboard`` (or
``ctx.world["blackboard"]``): give the run a world that has one, e.g. with
:data:`blackboard_world` in the schemas module.  Entries the tree's own scripts use
(docs/bt.md) live in the RS program instead.

Examples
--------
>>> @leaf("Wait")
... async def wait(ctx, **ports):
...     await ctx.sleep(1)
>>> wait.name, wait.params
('Wait', ())
"""

from __future__ import annotations

import inspect
import random
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass
from typing import Any

from ..expressions import Value
from ..kernel.api import Abort, SchemaFn, SchemaImpl, _where, world
from ..syntax.model import SchemaInfo

__all__ = ["Blackboard", "LeafImpl", "Script", "blackboard", "blackboard_world",
           "get_input", "leaf", "scripted_leaves", "set_output"]


@dataclass(frozen=True, eq=False)
class LeafImpl(SchemaImpl):
    """A leaf implementation: it takes whatever ports the tree gives the node (as
    keyword arguments) and has no RS ports or results."""

    def mismatch(self, info: SchemaInfo) -> str | None:
        if info.ins or info.outs:
            return (f"the leaf '{self.name}' ({self.where}) takes no RS ports, but its "
                    "declaration has some")
        if info.result_names:
            return (f"the leaf '{self.name}' ({self.where}) sets no results, but its "
                    f"declaration has {', '.join(info.result_names)}")
        return None


def leaf(name: str | None = None) -> Callable[[SchemaFn], LeafImpl]:
    """Declare ``async def fn(ctx, **ports)`` as the leaf node ``name`` of a tree
    (default: the function's name).  Return to succeed, raise
    :class:`~robotschemas.kernel.Abort` to fail; while it awaits it is RUNNING."""

    def wrap(fn: SchemaFn) -> LeafImpl:
        if not inspect.iscoroutinefunction(fn):
            raise TypeError(f"leaf {getattr(fn, '__name__', fn)!r} must be an async "
                            "function ('async def')")
        return LeafImpl(name or fn.__name__, (), (), (), (), fn, _where(fn))

    return wrap


class Blackboard(dict[str, Any]):
    """The leaves' blackboard of one run: entry name -> value."""


@world
def blackboard_world(rng: random.Random) -> Any:
    """A world that is just a blackboard (put it in a schemas module to use it)."""

    class World:
        def __init__(self) -> None:
            self.blackboard = Blackboard()

    return World()


def blackboard(ctx: Any) -> dict[str, Any]:
    """The run-time blackboard of the run ``ctx`` belongs to."""
    w = ctx.world
    found = getattr(w, "blackboard", None)
    if found is None and isinstance(w, Mapping):
        found = w.get("blackboard")
    if found is None:
        raise Abort("this run has no blackboard: give it a world with one "
                    "(robotschemas.bt.runtime.blackboard_world)")
    return found  # type: ignore[no-any-return]


def _key(text: Any) -> str | None:
    if isinstance(text, str) and text.startswith("{") and text.endswith("}"):
        return text[1:-1].lstrip("@") or None
    return None


def get_input(ctx: Any, port: str, default: Any = None) -> Any:
    """The value of input ``port``: the literal the XML gives, or the blackboard entry
    ``{key}`` it names (``default`` when the entry is not set)."""
    text = ctx.params.get(port)
    key = _key(text)
    if key is None:
        return default if text in (None, "") else text
    return blackboard(ctx).get(key, default)


def set_output(ctx: Any, port: str, value: Any) -> None:
    """Write ``value`` to the blackboard entry that output ``port`` names."""
    key = _key(ctx.params.get(port))
    if key is None:
        raise Abort(f"output port {port!r} names no blackboard entry")
    blackboard(ctx)[key] = value


@dataclass(frozen=True)
class Script:
    """What a scripted leaf does on one activation: end with ``outcome`` (``"success"``
    or ``"failure"``) after ``ticks`` ticks of RUNNING."""

    outcome: str
    ticks: int = 0


def scripted_leaves(scripts: Mapping[str, Iterable[Script]],
                    log: list[tuple[float, str, str, str]] | None = None) -> list[object]:
    """Leaves that follow ``scripts`` (node ID -> one :class:`Script` per activation,
    the last one repeated), for tests, demos and benchmarks; ``log`` collects
    ``(time, leaf, "start" | "end", outcome)``.  Returns schemas and a world."""
    table = {name: list(s) for name, s in scripts.items()}

    @world
    def counters(rng: random.Random) -> dict[str, Any]:
        return {"activations": {name: 0 for name in table}, "blackboard": Blackboard()}

    def make(name: str, plan: list[Script]) -> LeafImpl:
        async def run(ctx: Any, **ports: Value) -> None:
            seen = ctx.world["activations"]
            k = seen[name]
            seen[name] = k + 1
            step = plan[min(k, len(plan) - 1)]
            if log is not None:
                log.append((ctx.now, name, "start", ""))
            if step.ticks:
                await ctx.sleep(step.ticks)
            if log is not None:
                log.append((ctx.now, name, "end", step.outcome))
            if step.outcome != "success":
                raise Abort(f"{name} fails (script)")

        run.__name__ = name
        return leaf(name)(run)

    return [counters, *(make(n, p) for n, p in table.items())]


