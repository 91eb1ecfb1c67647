"""Schemas and world of the compliant move (compliant.rs).

The end-effector starts 1 m above a surface and T lowers it at 0.12 m per time unit;
touching (height <= 0) is the goal.  With probability 1/2 (decided by the run's seed)
an obstacle slides in 0.45 m above the surface at a random time between 2 and 6:
the effector stops on it, and IT detects it.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from robotschemas.kernel import Abort, schema, world

SPEED = 0.12  # m per time unit
STEP = 0.1  # control period


@dataclass
class Cell:
    height: float = 1.0
    obstacle_at: float | None = None  # when it appears
    obstacle_height: float = 0.45
    moving: bool = False
    track: list[tuple[float, float]] = field(default_factory=list)

    def obstacle(self, now: float) -> bool:
        return self.obstacle_at is not None and now >= self.obstacle_at

    def floor(self, now: float) -> float:
        if self.obstacle(now) and self.height >= self.obstacle_height:
            return self.obstacle_height
        return 0.0


@world
def make_world(rng):
    cell = Cell()
    if rng.random() < 0.5:
        cell.obstacle_at = round(rng.uniform(2.0, 6.0), 1)
    return cell


@schema("T")
async def move(ctx):
    """The compliant move: lower the effector; stop (but keep pushing) on contact."""
    cell = ctx.world
    cell.moving = True
    try:
        while True:
            await ctx.sleep(STEP)
            cell.height = max(cell.floor(ctx.now), cell.height - SPEED * STEP)
            cell.track.append((ctx.now, cell.height))
    finally:
        cell.moving = False


@schema("GT")
async def goal(ctx):
    """The goal condition: the effector touches the surface."""
    while ctx.world.height > 1e-9:
        await ctx.sleep(STEP)
    ctx.log("contact with the surface")


@schema("IT")
async def invariant(ctx):
    """The task invariant: the way down is clear (aborts when it is not)."""
    while not ctx.world.obstacle(ctx.now):
        await ctx.sleep(STEP)
    raise Abort("an obstacle is in the way")
