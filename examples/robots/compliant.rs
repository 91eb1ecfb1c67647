// The compliant move with a goal and an invariant, (13), (14) and (29).
//
// T moves the end-effector down towards a surface, GT (the goal condition) ends when
// the effector touches it, IT (the task invariant) aborts when an obstacle appears
// between the effector and the surface.  With '##' an ended goal leaves the invariant
// running (Plan14 dangles when the move succeeds); with '#' every process dies as soon
// as any of them does (29).  Whether an obstacle appears, and when, is the seed's
// choice: seed 0 puts an obstacle in the way, seed 1 leaves the way clear.
//
//   rs run examples/robots/compliant.rs Plan29 --schemas examples/robots/compliant.py
//       --seed 0 --timeline compliant.svg

schema GT
schema T
schema IT

Plan13 = GT ## T
Plan14 = IT ## (GT ## T)
Plan29 = (GT # T) # IT
