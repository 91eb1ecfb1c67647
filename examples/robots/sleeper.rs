// The sleeper radio of the paper, (26) and (30).
//
// Pressing the button reads the timer dial (Dial dies with the dial's value v when
// the button kills it: results survive a kill) and plays the radio for v.  In (30) a
// second press during play resets the timer: the plan starts over.
//
//   rs run examples/robots/sleeper.rs Sleeper30 --schemas examples/robots/sleeper.py
//       --until 40 --timeline sleeper.svg

port press: 0..1

schema Button(press)()
schema Dial <v: 0..9>
schema Radio

Sleeper26 = (Button ## Dial<v>) : (DELAY[v] ## Radio)
Sleeper30 = (Button # Dial<v>) : ((Radio # DELAY[v] # Button) ; Sleeper30)
