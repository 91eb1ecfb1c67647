// The tray assembly line of the paper, (35) and (36).
//
// Tray<t> ends when a tray of components for assembly model t arrives at the station
// (it aborts when the day's feed is over); Assemble[t] is the assembly plan for model t.
// With one robot, ':;' assembles one tray at a time (35; the paper prints '::' but its
// text asks for the synchronous operator).  With a pool of robots, Robot<r> ends when
// robot r is free, and '::' runs several assemblies at once (36).  The line stops,
// with abort, once the feed is over and every assembly in progress has finished.
//
//   rs run examples/robots/trays.rs Line36 --schemas examples/robots/trays.py
//       --timeline trays.svg

schema Tray <t>
schema Robot <r>
schema Assemble[t]
schema AssembleWith[t, r]

Line35 = Tray<t> :; Assemble[t]
Line36 = (Tray<t>, Robot<r>) :: AssembleWith[t, r]
