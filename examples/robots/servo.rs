// The joint position servo of the paper, (7).
//
// Jpos reports the position x of joint i, Jset drives the motor signal u so that x
// follows the set-point on s, Jmot applies u to the joint's motor.  The assemblage
// hides x and u and exposes Jset's set-point port as s.  Servo adds a goal condition
// (13): Settled ends once the joint rests at its set-point, which kills the servo.
//
//   rs run examples/robots/servo.rs Servo --schemas examples/robots/servo.py
//       --timeline servo.svg

schema Jpos[i]()(x)
schema Jset(s, x)(u)
schema Jmot[i](u)()
schema Settled[i, tol]

Joint[i](s)() = [Jpos[i]()(x), Jset(s, x)(u), Jmot[i](u)()]
    connect { Jpos.x -> Jset.x, Jset.u -> Jmot.u }
    expose { Jset.s as s }

Servo = Settled[1, 0.005] ## Joint[1]
Track = DELAY[40] ## Joint[1]         // follow the operator's set-points for 40 units
