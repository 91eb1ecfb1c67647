"""Behaviour trees in: BehaviorTree.CPP XML imported as RS (``docs/bt.md``)."""
