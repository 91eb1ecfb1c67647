"""Schemas and world of the button and light machine (machine.rs).

The world is a bulb that records when it was lit; the environment is a person who
presses the button at t=2 and releases it at t=5.
"""

from __future__ import annotations

import asyncio
from dataclasses import dataclass, field

from robotschemas.kernel import environment, schema, world


@dataclass
class Bulb:
    lit: list[tuple[float, float]] = field(default_factory=list)  # (on, off) intervals
    since: float | None = None


@world
def make_world(rng):
    return Bulb()


@schema("Button(press)() <t: 0..9>")
async def button(ctx):
    """Ends when the button is released, with the whole time it was held down."""
    while await ctx.read("press") != 1:
        pass
    down = ctx.now
    while await ctx.read("press") != 0:
        pass
    ctx.results["t"] = round(ctx.now - down)


@schema("Light")
async def light(ctx):
    """The bulb is lit for as long as this instance lives."""
    bulb = ctx.world
    bulb.since = ctx.now
    try:
        await asyncio.Event().wait()  # until killed
    finally:
        bulb.lit.append((bulb.since, ctx.now))
        bulb.since = None


@environment
async def person(env):
    await env.sleep_until(2)
    await env.write("press", 1)
    await env.sleep_until(5)
    await env.write("press", 0)
