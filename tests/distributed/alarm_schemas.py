"""The alarm clock's schemas for the distributed tests: the bell notes each ring in
the trace (the example's bell writes into its node's world, which stays on its node)."""

from __future__ import annotations

import asyncio

from robotschemas.kernel import schema


@schema("Button(press)()")
async def button(ctx):
    """Ends when the button is pressed."""
    while await ctx.read("press") != 1:
        pass


@schema("Ring")
async def ring(ctx):
    """Notes that it rings, then rings until it is killed."""
    ctx.log("ring")
    await asyncio.Event().wait()
