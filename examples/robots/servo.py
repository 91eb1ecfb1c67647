"""Schemas and world of the joint position servo (servo.rs).

The world is one rotary joint: inertia J, viscous friction b, a motor whose torque is
limited to +-U_MAX, integrated in small steps up to whatever time a schema asks about.
Jpos samples the position every 0.1 time units; Jset is a PD controller; Jmot holds the
last motor command.  The operator sets the target to 1.0 rad at t=0 and to -0.5 rad at
t=20.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from robotschemas.kernel import environment, schema, world

J, B, U_MAX = 2.0, 0.3, 1.0  # kg m^2, N m s, N m
KP, KD = 2.0, 1.2  # PD gains of Jset
SAMPLE = 0.1  # time units between two position reports


@dataclass
class Joint:
    angle: float = 0.0
    speed: float = 0.0
    torque: float = 0.0
    time: float = 0.0
    setpoint: float | None = None
    history: list[tuple[float, float, float]] = field(default_factory=list)

    def advance(self, t: float, dt: float = 0.002) -> None:
        """Integrate the dynamics (semi-implicit Euler) up to time t."""
        while self.time < t - 1e-12:
            h = min(dt, t - self.time)
            accel = (self.torque - B * self.speed) / J
            self.speed += accel * h
            self.angle += self.speed * h
            self.time += h
        self.history.append((t, self.angle, self.torque))


@dataclass
class Arm:
    joints: dict[int, Joint] = field(default_factory=lambda: {1: Joint()})


@world
def make_world(rng):
    return Arm()


@schema("Jpos[i]()(x)")
async def jpos(ctx, i):
    """Reports the joint's position, every SAMPLE time units."""
    joint = ctx.world.joints[i]
    while True:
        await ctx.sleep(SAMPLE)
        joint.advance(ctx.now)
        await ctx.write("x", round(joint.angle, 5))


@schema("Jset(s, x)(u)")
async def jset(ctx):
    """PD control of the position towards the set-point (a new one may come any time)."""
    target = await ctx.read("s")
    previous = None
    while True:
        x = await ctx.read("x")
        newer = ctx.poll("s")
        if newer is not None:
            target = newer
        rate = 0.0 if previous is None else (x - previous) / SAMPLE
        previous = x
        await ctx.write("u", KP * (target - x) - KD * rate)


@schema("Jmot[i](u)()")
async def jmot(ctx, i):
    """Applies the motor signal (saturated) to the joint."""
    joint = ctx.world.joints[i]
    try:
        while True:
            u = await ctx.read("u")
            joint.advance(ctx.now)
            joint.torque = max(-U_MAX, min(U_MAX, u))
    finally:
        joint.torque = 0.0  # the motor stops with its schema


@schema("Settled[i, tol]")
async def settled(ctx, i, tol):
    """The goal condition: the joint rests at the set-point."""
    joint = ctx.world.joints[i]
    while True:
        await ctx.sleep(0.25)
        joint.advance(ctx.now)
        if joint.setpoint is not None and abs(joint.angle - joint.setpoint) < tol \
                and abs(joint.speed) < tol:
            ctx.log(f"settled at {joint.angle:.4f} rad")
            return


@environment
async def operator(env):
    for t, target in ((0, 1.0), (20, -0.5)):
        await env.sleep_until(t)
        env.world.joints[1].setpoint = target
        await env.write("s", target)
