"""Schemas and world of the sleeper radio (sleeper.rs).

The world has a timer knob (set to 4 at first, turned to 6 at t=12) and a radio that
records when it played; the listener presses the button at t=2, t=9, t=12 and t=14.
"""

from __future__ import annotations

import asyncio
from dataclasses import dataclass, field

from robotschemas.kernel import environment, schema, world


@dataclass
class Bedroom:
    knob: int = 4
    played: list[tuple[float, float]] = field(default_factory=list)


@world
def make_world(rng):
    return Bedroom()


@schema("Button(press)()")
async def button(ctx):
    while await ctx.read("press") != 1:
        pass


@schema("Dial <v: 0..9>")
async def dial(ctx):
    """Follows the knob; its last reading is its result when it is killed."""
    while True:
        ctx.results["v"] = ctx.world.knob
        await ctx.sleep(0.5)


@schema("Radio")
async def radio(ctx):
    start = ctx.now
    try:
        await asyncio.Event().wait()
    finally:
        ctx.world.played.append((start, ctx.now))


@environment
async def listener(env):
    for t in (2, 9, 12, 14):
        await env.sleep_until(t)
        if t == 12:
            env.world.knob = 6
        await env.write("press", 1)
