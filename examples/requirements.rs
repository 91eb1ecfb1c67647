// The paper's examples with their requirements, proved by `rs verify` (`make demo` runs
// `rs verify examples/requirements.rs`; docs/properties.md explains the notation).
//
// The paper's basic schemas are abstract; here they are made concrete enough that the
// requirements say something.  Sensors and operators are the environment: a write
// `contact?1` is the contact sensor firing, `press?2` the button held for 2 units.  A
// process's progress shows as a transfer on a network connection (`ring.1`, taken at
// once, as every step of the plan is) or as the plan's end (@ok, @abort).  The
// environment's reads of outputs (`lamp!1`) may wait: they say little about time.

port contact, obstacle, step, button, ring, press: 0..3, lamp, tray: 1..2, robot: 1..2,
    back: 1..2, done: 1..2

// ---- the compliant move (29): GT is the goal condition (contact with the surface), T
// the move (one step every time unit, for ever), IT the invariant (no obstacle)
GT = IN[contact]<c>
T = DELAY[1] :; OUT[step, 1]
IT = IN[obstacle]<o> : ABORT
Plan29 = (GT # T) # IT

// the goal condition ends the move: once contact is sensed the plan ends, at once
property GoalEnds = Plan29 |= always (contact?_ -> eventually[<=0] @end)
// it succeeds only through its goal
property OkByGoal = Plan29 |= precedence(contact?_, @ok)
// and the invariant stops it at once too
property ObstacleEnds = Plan29 |= always (obstacle?_ -> eventually[<=0] @end)
// the move itself never ends the plan
property MoveGoesOn = Plan29 |= (not @end) unless (contact?_ or obstacle?_)

// ---- the alarm clock (37): rings every period until cancelled, ends ok by the cancel
// time.  The bell is a second component that hears every ring.
Button = IN[button]<b>
Ringer = OUT[ring, 1] ; INF
Repeater[t1, t2] = Button # (DELAY[t1] :; (Ringer # DELAY[t2]))
Bell = IN[ring]<r> :; NULL
Alarm = Repeater[5, 2] ## Bell

// it rings every period (5 + 2 units): a ring, or the end, within every 7 ticks
property Rings = Alarm |= always eventually[<=7] (ring.1 or @end)
// it rings not before the first 5 units have passed
property Sleeps = Alarm |= always[<=4] not ring.1
// the cancel ends it ok, at once
property Cancel = Alarm |= always (button?_ -> eventually[<=0] @ok)
property NoAbort = Alarm |= never @abort

// ---- the button and light machine (25): the light stays on for as long as the
// button was held (t units); by Definition 7 the two IN[press]<t> are one SI
Light = OUT[lamp, 1] ; INF
Machine25 = IN[press]<t> : DELAY[t] ## IN[press]<t> : Light

// one press is enough (both contexts see the same SI): the machine then always ends
property OnePress = Machine25 |= always (press?_ -> eventually @end)
// held for 2 units, the light is on for 2 units: the machine ends ok after exactly 2
property HeldTwo = Machine25 |= (not press?_) unless (press?2 -> always[<=1] not @end and eventually[<=2] @ok)

// ---- the tray line (36): trays and free robots start assemblies that run at once
// (::); an assembly takes 2 units, reports its model on done and frees its robot
Feed = OUT[tray, 1] ; OUT[tray, 2] ; OUT[tray, 1]
Pool = OUT[robot, 1] ; OUT[robot, 2] ; (IN[back]<r> :; OUT[robot, r])
Assemble[t, r] = DELAY[2] ; OUT[done, t] ; OUT[back, r]
Line36 = (IN[tray]<t>, IN[robot]<r>) :: Assemble[t, r]
Sink = IN[done]<d> :; NULL
Plant36 = (Line36, Feed, Pool, Sink)

// no tray is lost: every tray that reaches the line comes out assembled, same model
property NoTrayLost = Plant36 |= always (tray.x -> eventually done.x)
