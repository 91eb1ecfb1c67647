// Nav2's control and decorator nodes (ROS 2 Navigation), written in RS from their
// documented behaviour.  docs/bt.md says what each one becomes and what is left out.
// Child1, Child2 stand for a node's children, Rest for the same node over the
// remaining children (NAME__last: the node over its last child).

// the helpers every imported program has
BtHang[k] = INF
automaton BtIf[c] {
    initial s0
    ok s1
    s0 -> s1 when c : tau
}

schema Child1
schema Child2
schema Rest

// PipelineSequence: the first child until it succeeds; then the rest, while the first
// runs again one tick after each of its successes; any failure fails the whole; the
// last child's success ends it.
PipelineSequence = Child1 : (Rest # PipelineSequence_again)
PipelineSequence__last = Child1
PipelineSequence_again = DELAY[1] ; (Child1 : PipelineSequence_again)

// RecoveryNode: the first child; when it fails, the second (the recovery) and, when
// that succeeds, the first again, at most number_of_retries times.  It succeeds when
// the first child does, and fails when the recovery fails or the retries are used up.
// bt-default RecoveryNode number_of_retries = 1
RecoveryNode[number_of_retries] = IN[nav_k]<nav_v> # RecoveryNode_try[number_of_retries]
RecoveryNode_try[n] = (Child1 : OUT[nav_k, 1] : BtHang[-1])
    ; ((BtIf[n > 0] : Child2 : RecoveryNode_try[n - 1]) # (BtIf[n <= 0] : ABORT))

// RoundRobin: the children in turn until one succeeds; it fails when all have failed.
// The child it starts with next time (the one after the last success) is not
// remembered: every run starts at the first child.
RoundRobin = IN[nav_r]<nav_v> # ((Child1 : OUT[nav_r, 1] : BtHang[-2]) ; Rest)
RoundRobin__last = Child1

// PersistentSequence: a sequence (the index it keeps on the blackboard is not read).
PersistentSequence = Child1 : Rest
PersistentSequence__last = Child1

// RateController, DistanceController, SpeedController, GoalUpdatedController: when
// the child is ticked again depends on time, on the robot's motion or on a new goal;
// every activation runs the child once and ends as it ends (an abstract child may take
// any time, which covers the waiting).
RateController = Child1
DistanceController = Child1
SpeedController = Child1
GoalUpdatedController = Child1

// GoalUpdater, SingleTrigger: the child, once per activation.
GoalUpdater = Child1
SingleTrigger = Child1

// PathLongerOnApproach: the child only when a longer path appears near the goal (the
// robot's business: either may happen), else success at once.
PathLongerOnApproach = NavMaybe<c> : (BtIf[c == 0] # (BtIf[c == 1] : Child1))
automaton NavMaybe <c> {
    initial s0
    ok s1
    s0 -> s1 : c := 0
    s0 -> s1 : c := 1
}
