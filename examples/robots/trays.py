"""Schemas and world of the tray assembly line (trays.rs).

Twelve trays arrive on a conveyor at random times (on average every 2.5 time units,
from the run's seed), each for a gear (4 units to assemble) or a pump (7 units).  The
station has two robots; an assembly holds its robot until it is done.
"""

from __future__ import annotations

import asyncio
from dataclasses import dataclass, field

from robotschemas.kernel import Abort, schema, world

WORK = {"gear": 4.0, "pump": 7.0}
TRAYS = 12


@dataclass
class Station:
    arrivals: list[tuple[float, str]]  # (time, model), in time order
    robots: dict[str, bool] = field(default_factory=lambda: {"r1": True, "r2": True})
    freed: asyncio.Event | None = None
    done: list[tuple[float, str, str]] = field(default_factory=list)  # (time, model, robot)
    waiting: list[tuple[float, int]] = field(default_factory=list)  # trays waiting

    def changed(self) -> None:
        if self.freed is not None:
            self.freed.set()
            self.freed = None


@world
def make_world(rng):
    t, arrivals = 0.0, []
    for _ in range(TRAYS):
        t += rng.expovariate(1 / 2.5)
        arrivals.append((round(t, 2), rng.choice(["gear", "pump"])))
    return Station(arrivals)


@schema("Tray <t>")
async def tray(ctx):
    """Waits for the next tray; its model is the result."""
    station = ctx.world
    if not station.arrivals:
        raise Abort("no more trays today")
    when, model = station.arrivals.pop(0)
    await ctx.sleep_until(max(when, ctx.now))
    ctx.results["t"] = model


@schema("Robot <r>")
async def robot(ctx):
    """Ends when a robot is free, with its name (the robot is then taken)."""
    station = ctx.world
    while True:
        free = [r for r, ok in station.robots.items() if ok]
        if free:
            station.robots[free[0]] = False
            ctx.results["r"] = free[0]
            return
        station.freed = station.freed or asyncio.Event()
        await station.freed.wait()


async def assemble(ctx, t: str, r: str) -> None:
    station = ctx.world
    try:
        await ctx.sleep(WORK[t])
        station.done.append((ctx.now, t, r))
    finally:
        if r in station.robots:
            station.robots[r] = True
            station.changed()


@schema("Assemble[t]")
async def assemble_one(ctx, t):
    await assemble(ctx, t, "r1")


@schema("AssembleWith[t, r]")
async def assemble_with(ctx, t, r):
    await assemble(ctx, t, r)
