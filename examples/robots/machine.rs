// The button and light machine of the paper, (24) and (25).
//
// When the button is pressed and released, a bulb lights up for as long as the
// button was held down.  Button ends with the time t it was held; DELAY[t] then kills
// the Light.  (25) is (24) after distributing ':' over '##'; by Definition 7 the two
// Button<t> terms are ONE instance, so both plans behave the same (compare the runs).
//
//   rs run examples/robots/machine.rs Machine24 --schemas examples/robots/machine.py
//       --timeline machine.svg

port press: 0..1            // 1: the button goes down, 0: it comes up

schema Button(press)() <t: 0..9>
schema Light

Machine24 = Button<t> : (DELAY[t] ## Light)
Machine25 = Button<t> : DELAY[t] ## Button<t> : Light
