"""Python leaves for fetch.xml, in a small simulated world:
``rs run examples/bt/fetch.xml Fetch --schemas examples/bt/fetch_leaves.py``.

Each leaf is ``@leaf("NodeID")``: returning is SUCCESS, raising Abort is FAILURE, and
while it awaits ``ctx.sleep`` it is RUNNING (one tick is one time unit).
"""

from robotschemas.bt.runtime import Blackboard, get_input, leaf, set_output
from robotschemas.kernel import Abort, world


class World:
    def __init__(self, rng):
        self.rng = rng
        self.blackboard = Blackboard()
        self.door_open = False
        self.door_locked = rng.random() < 0.2
        self.room = "hall"
        self.holding = None
        self.grasp_tries = 0


@world
def make_world(rng):
    return World(rng)

@leaf("IsDoorOpen")
async def is_door_open(ctx, **ports):
    if not ctx.world.door_open:
        raise Abort("the door is shut")


@leaf("OpenDoor")
async def open_door(ctx, **ports):
    await ctx.sleep(2)
    if ctx.world.door_locked or ctx.random.random() < 0.5:
        raise Abort("the handle slipped")
    ctx.world.door_open = True


@leaf("IsDoorLocked")
async def is_door_locked(ctx, **ports):
    if not ctx.world.door_locked:
        raise Abort("not locked")


@leaf("PushDoor")
async def push_door(ctx, **ports):
    await ctx.sleep(1)
    ctx.world.door_open = True


@leaf("DriveThrough")
async def drive_through(ctx, **ports):
    if not ctx.world.door_open:
        raise Abort("the door is shut")
    await ctx.sleep(3)
    ctx.world.room = "kitchen" if ctx.world.room == "hall" else "hall"
    ctx.world.door_open = False
    set_output(ctx, "target", ctx.world.room)


@leaf("DetectCup")
async def detect_cup(ctx, **ports):
    await ctx.sleep(1)
    set_output(ctx, "cup", "red cup")


@leaf("Grasp")
async def grasp(ctx, **ports):
    ctx.world.grasp_tries += 1
    await ctx.sleep(2)
    if ctx.world.grasp_tries < 2:
        raise Abort("missed")
    ctx.world.holding = get_input(ctx, "cup")


@leaf("Say")
async def say(ctx, **ports):
    ctx.log(str(get_input(ctx, "text")))
