// Acquire of the paper, (11): locate an object of model m, then grasp it.
//
// Locate[m] sweeps the robot's camera over the table and ends with a pointer si to
// the nearest free object of model m (it aborts when there is none); Grasp[si] moves
// the arm there and closes the gripper.  Tidy puts two cups and a box in the bin; the
// ball it also asks for is not on the table, so that Acquire aborts (':' aborts at
// once when Locate aborts) and ';' carries on regardless.
//
//   rs run examples/robots/acquire.rs Tidy --schemas examples/robots/acquire.py
//       --timeline acquire.svg

schema Locate[m] <si>
schema Grasp[i]
schema Stow[i]

Acquire[m] <si> = Locate[m]<si> : Grasp[si]

Fetch[m] = Acquire[m]<si> : Stow[si]

Tidy = Fetch["cup"] ; Fetch["box"] ; Fetch["ball"] ; Fetch["cup"]
