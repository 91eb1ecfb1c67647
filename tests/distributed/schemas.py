"""Python schemas for the distributed kernel's tests (every worker loads this file)."""

from __future__ import annotations

import asyncio
import os

from robotschemas.kernel import schema


@schema("Src[n]()(x)")
async def src(ctx, n):
    """Writes 0, 1, ..., n-1 on x, one per time unit."""
    for i in range(n):
        await ctx.write("x", i)
        await ctx.sleep(1)


@schema("Sink(y)()")
async def sink(ctx):
    """Reads y for ever, noting each value."""
    while True:
        v = await ctx.read("y")
        ctx.log(f"got {v}")


@schema("Forever")
async def forever(ctx):
    """Runs until it is killed."""
    await asyncio.Event().wait()


@schema("Pid <p>")
async def pid(ctx):
    """Binds the OS process id it runs in, then runs until killed."""
    ctx.results["p"] = os.getpid()
    await asyncio.Event().wait()


@schema("Work[v]()(out)")
async def work(ctx, v):
    """Takes one time unit, then writes v * 10 on out."""
    await ctx.sleep(1)
    await ctx.write("out", v * 10)
