// The alarm clock of the paper, (37).
//
// The alarm rings for t2 when first triggered, sleeps for t1, and rings again,
// periodically, until the cancel button is pressed.  ':;' sequences the two delays:
// DELAY[t2] kills Ring after t2, DELAY[t1] spaces the rings.  The button kills it all.
//
//   rs run examples/robots/alarm.rs Alarm --schemas examples/robots/alarm.py
//       --timeline alarm.svg

port press: 0..1

schema Button(press)()
schema Ring

Repeater[t1, t2] = Button # (DELAY[t1] :; (Ring # DELAY[t2]))

Alarm = Repeater[5, 2]
