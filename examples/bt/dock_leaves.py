"""Python leaves for dock.xml, in a small simulated world:
``rs run examples/bt/dock.xml GoToDock --models examples/bt/dock_models.xml
--schemas examples/bt/dock_leaves.py --seed 1``.

Each leaf is ``@leaf("NodeID")``: returning is SUCCESS, raising Abort is FAILURE, and
while it awaits ``ctx.sleep`` it is RUNNING (one tick is one time unit).
"""

from robotschemas.bt.runtime import Blackboard, get_input, leaf, set_output
from robotschemas.kernel import Abort, world


class World:
    def __init__(self):
        self.blackboard = Blackboard()
        self.path_ok = True


@world
def make_world(rng):
    return World()


@leaf("ComputePathToDock")
async def compute_path(ctx, **ports):
    await ctx.sleep(1)
    set_output(ctx, "path", "path-to-dock")


@leaf("IsPathValid")
async def is_path_valid(ctx, **ports):
    if get_input(ctx, "path") is None or not ctx.world.path_ok:
        raise Abort("no valid path")


@leaf("FollowPath")
async def follow_path(ctx, **ports):
    await ctx.sleep(6)
    if ctx.now < 8:  # the first approach is blocked
        ctx.world.path_ok = True
        raise Abort("blocked")


@leaf("AlignWithDock")
async def align(ctx, **ports):
    await ctx.sleep(2)


@leaf("GoalUpdated")
async def goal_updated(ctx, **ports):
    raise Abort("same goal")


@leaf("ClearCostmap")
async def clear_costmap(ctx, **ports):
    await ctx.sleep(1)


@leaf("Spin")
async def spin(ctx, **ports):
    await ctx.sleep(2)


@leaf("WaitFor")
async def wait_for(ctx, **ports):
    await ctx.sleep(2)


@leaf("BackUp")
async def back_up(ctx, **ports):
    await ctx.sleep(1)
