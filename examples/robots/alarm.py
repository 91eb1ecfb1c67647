"""Schemas and world of the alarm clock (alarm.rs): a bell that records when it rang,
and a sleeper who presses the cancel button at t=30."""

from __future__ import annotations

import asyncio
from dataclasses import dataclass, field

from robotschemas.kernel import environment, schema, world


@dataclass
class Bell:
    rang: list[tuple[float, float]] = field(default_factory=list)


@world
def make_world(rng):
    return Bell()


@schema("Button(press)()")
async def button(ctx):
    """Ends when the button is pressed."""
    while await ctx.read("press") != 1:
        pass


@schema("Ring")
async def ring(ctx):
    """The bell rings for as long as this instance lives."""
    start = ctx.now
    try:
        await asyncio.Event().wait()
    finally:
        ctx.world.rang.append((start, ctx.now))


@environment
async def sleeper(env):
    await env.sleep_until(30)
    await env.write("press", 1)
