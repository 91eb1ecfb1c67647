"""Schemas and world of Acquire (acquire.rs).

The world is a table with objects at positions (metres), a bin, and an arm whose
gripper moves at 0.25 m per time unit.  Locate sweeps the camera (0.4 units per object
looked at) and picks the nearest free object of the model; Grasp moves there and closes
the gripper (0.5 units); Stow carries the object to the bin and lets go.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from robotschemas.kernel import Abort, schema, world

SPEED = 0.25  # metres per time unit


@dataclass
class Thing:
    id: str
    model: str
    x: float
    y: float
    where: str = "table"  # table | gripper | bin


@dataclass
class Table:
    things: dict[str, Thing]
    arm: tuple[float, float] = (0.0, 0.0)
    bin: tuple[float, float] = (-0.4, 0.3)
    holding: str | None = None
    log: list[tuple[float, str]] = field(default_factory=list)


@world
def make_world(rng):
    things = [Thing("cup-1", "cup", 0.55, 0.20), Thing("box-1", "box", 0.30, -0.35),
              Thing("cup-2", "cup", 0.80, -0.10)]
    for t in things:  # a little sensor noise in where things lie
        t.x += rng.uniform(-0.02, 0.02)
        t.y += rng.uniform(-0.02, 0.02)
    return Table({t.id: t for t in things})


async def move_to(ctx, x: float, y: float) -> None:
    table = ctx.world
    ax, ay = table.arm
    await ctx.sleep(math.hypot(x - ax, y - ay) / SPEED)
    table.arm = (x, y)


@schema("Locate[m] <si>")
async def locate(ctx, m):
    table = ctx.world
    free = [t for t in table.things.values() if t.where == "table"]
    await ctx.sleep(0.4 * max(1, len(free)))  # look at every object on the table
    ax, ay = table.arm
    matches = sorted((math.hypot(t.x - ax, t.y - ay), t.id) for t in free if t.model == m)
    if not matches:
        raise Abort(f"no {m} on the table")
    ctx.results["si"] = matches[0][1]


@schema("Grasp[i]")
async def grasp(ctx, i):
    table = ctx.world
    thing = table.things[i]
    await move_to(ctx, thing.x, thing.y)
    await ctx.sleep(0.5)  # close the gripper
    if thing.where != "table":
        raise Abort(f"{i} is gone")
    thing.where = "gripper"
    table.holding = i
    table.log.append((ctx.now, f"grasped {i}"))


@schema("Stow[i]")
async def stow(ctx, i):
    table = ctx.world
    await move_to(ctx, *table.bin)
    table.things[i].where = "bin"
    table.holding = None
    table.log.append((ctx.now, f"stowed {i}"))
