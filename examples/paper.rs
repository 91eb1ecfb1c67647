// Every numbered equation of Lyons, "Fundamentals of RS, Part II" from (5) to (37)
// that defines or relates processes, in the notation of docs/language.md.
//
// Names are suffixed with the equation number where the paper reuses a name
// (T, Plan, Sleeper, ...).  An equation that relates two processes, "X = Y", is
// written as two definitions, EqN_lhs and EqN_rhs, so that `rs equal` can test it.
// Basic schemas the paper only names are declared with `schema`.

port a, b, x, u, s, p, q

// ---------------------------------------------------------------- schemas used
schema A
schema B
schema C
schema P
schema Q
schema R
schema A1
schema A2
schema A3
schema T1
schema T2
schema T3
schema T4
schema T5
schema GT
schema IT
schema T
schema Jpos[i]()(x)
schema Jset(s, x)(u)
schema Jmot[i](u)()
schema Locate[m] <si>
schema Grasp[i]
schema Select[phi, n] <x>
schema SelA[x]
schema SelB[y]
schema Robot[r_set] <r>
schema DoX[r]
schema DoY[r]
schema Button <t>
schema Light
schema Dial <v>
schema Radio
schema Tray <t>
schema Robot2 <r>
schema Assemble[t]
schema Assemble2[t, r]
schema Ring
schema QV[v1, v2]
schema PV <v1, v2>

// (5) an assemblage of SIs (hiding its internal network)
Assem5 = [A1, A2, A3]

// (6) a network: the same without hiding
Net6 = (A1, A2, A3)

// (7) the position servo for joint i
Joint7[i](s)() = [Jpos[i]()(x), Jset(s, x)(u), Jmot[i](u)()]
    connect { Jpos.x -> Jset.x, Jset.u -> Jmot.u }
    expose { Jset.s as s }

// (8) sequential composition
T8 = P ; Q

// (9) two concurrent streams, then T5
T9 = [T1 ; T2, T3 ; T4] ; T5

// (10) precondition composition passing v1, v2
T10 = PV<v1, v2> : QV[v1, v2]

// (11) locate an object of model m, then grasp it
Acquire11[m] = Locate[m]<si> : Grasp[si]

// (12) unidirectional transcondition
T12 = P ## Q

// (13) the goal condition GT ends the task T (the paper's text prints "GT # #T")
Plan13 = GT ## T

// (14) the invariant IT ends the goal-conditioned task
Plan14 = IT ## (GT ## T)

// (15) read p, write the value on q
Relay15 = IN[p]<v> : OUT[q, v]

// (16) two plans whose last processes start at the same time
T1_16[t1, t2] = DELAY[t1] ; DELAY[t2] ; A
T2_16[t1, t2] = DELAY[t1 + t2] ; B

// (17) a restriction: AX is A with its first parameter fixed (x = 3 here)
schema A3p[v1, v2, v3]
AX17[v1, v2] == A3p[3, v1, v2]

// (18) STOP == NULL and (19) LOCATE[m]<i> == EXISTS[m]<i> are built in as primitives;
// their uses:
Stop18 = STOP
Locate19 = LOCATE[Light]<i>
Exists19 = EXISTS[Light]<i>

// (21) two Selects with the same parameters denote ONE SI (Definition 7)
T21 = (Select["phi", 4]<x> : SelA[x], Select["phi", 4]<y> : SelB[y])

// (22) restrictions make them distinct schemas
Select1<x> == Select["phi", 4]<x>
Select2<x> == Select["phi", 4]<x>
T22 = (Select1<x> : SelA[x], Select2<y> : SelB[y])

// (23) joining two plan segments sequentially, and its simplification
Eq23_lhs[rs] = Robot[rs]<r> : DoY[r] ; Robot[rs]<r> : DoX[r]
Eq23_rhs[rs] = Robot[rs]<r> : (DoY[r] ; DoX[r])

// (24) the button and light machine
Machine24 = Button<t> : (DELAY[t] ## Light)

// (25) the same after distribution
Machine25 = Button<t> : DELAY[t] ## Button<t> : Light

// (26) the sleeper radio (the paper's text prints "Delay," for Delay_v)
Sleeper26 = (Button ## Dial<v>) : (DELAY[v] ## Radio)

// (27) bidirectional transcondition
T27 = P # Q

// (28) # defined by ##
Eq28_lhs = A # B
Eq28_rhs = A ## B ## A

// (29) goal, task and invariant, nothing left dangling
Plan29 = (GT # T) # IT

// (30) the sleeper radio that a second button press resets
Sleeper30 = (Button # Dial<v>) : ((Radio # DELAY[v] # Button) ; Sleeper30)

// (31) asynchronous recurring precondition
T31 = PV<v1, v2> :: QV[v1, v2]

// (32) :: defined by : and the network
Eq32_lhs = A :: B
Eq32_rhs = A : (B, A :: B)

// (33) synchronous recurring precondition (the paper's text prints "::" for ":;")
T33 = PV<v1, v2> :; QV[v1, v2]

// (34) :; defined by : and ; (the paper's text prints "::" for ":;")
Eq34_lhs = A :; B
Eq34_rhs = A : (B ; A :; B)

// (35) one assembly at a time, as trays arrive: the text ("when the previous tray has
// been finished") asks for the synchronous operator, so :; is written here
Line35 = Tray<t> :; Assemble[t]

// (36) with robots, several assemblies at once: asynchronous
Line36 = (Tray<t>, Robot2<r>) :: Assemble2[t, r]

// (37) the alarm clock: ring for t2, sleep t1, again, until the button is pressed
Repeater37[t1, t2] = Button # (DELAY[t1] :; (Ring # DELAY[t2]))

// Section 4: RAN : (A, B) is not (RAN : A, RAN : B) for distinct SIs, but by
// Definition 7 the two RAN terms of the network are ONE SI, so the paper asserts
// RAN : (A, B) = (RAN : A, RAN : B).
Ran4_lhs = RAN : (A, B)
Ran4_rhs = (RAN : A, RAN : B)
