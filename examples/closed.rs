// The paper's examples made closed enough to analyse: abstract schemas replaced by
// primitives or small automata, so every answer is about a concrete behaviour.
// `make demo` analyses the definitions below.

port p, q, a, b, x1, x2, x3, button, ring

// (15) read p, write the value on q
Relay15 = IN[p]<v> : OUT[q, v]

// (16) with A and B made observable: T1 writes a, T2 writes b; run side by side they
// write at the same tick (3), which `make test` checks on every path
T1_16 = DELAY[1] ; DELAY[2] ; OUT[a, 1]
T2_16 = DELAY[3] ; OUT[b, 1]
Both16 = (T1_16, T2_16)

// a ring of three relays: each passes what it reads to the next, for ever; one value
// is injected from p into the ring, which an assemblage hides
Relay(i)(o) = IN[i]<v> :; OUT[o, v]
Inject = IN[p]<v> : OUT[x1, v]
Ring3 = [Inject, Relay(x1)(x2) as r1, Relay(x2)(x3) as r2, Relay(x3)(x1) as r3]
    expose { Inject.p }

// (37) the alarm clock with primitives in place of its schemas: the button is a read of
// port button, ringing is one write on port ring
Button = IN[button]<pressed>
Ringer = OUT[ring, 1] ; INF
Alarm37 = Button # (DELAY[2] :; (Ringer # DELAY[1]))

// (24) the button and light machine: the light stays on for t ticks (t read from p)
Light = OUT[q, 1] ; INF
Machine24 = IN[p]<t> : (DELAY[t] ## Light)

// (13)/(29): a task that must be stopped by its goal condition, and the same with an
// invariant as well; the task itself never ends on its own
Task = OUT[a, 1] ; INF
Goal = IN[p]<done>
Invariant = IN[button]<broken> : ABORT
Plan13 = Goal ## Task
Plan29 = (Goal # Task) # Invariant
