"""The robot examples of examples/robots: each runs, does what its world says, and
(where the analyser can explore it) conforms to its semantics."""

from __future__ import annotations

import itertools
from pathlib import Path

import pytest

from robotschemas.kernel import conforms, run_file
from robotschemas.kernel.demo import EXAMPLES, examples_dir, run_example, run_examples

ROBOTS = examples_dir()


def example(name: str):  # type: ignore[no-untyped-def]
    (ex,) = [e for e in EXAMPLES if e.name == name]
    return run_example(ex)


def _conforms(plan: str, name: str, r) -> None:  # type: ignore[no-untyped-def]
    c = conforms((ROBOTS / plan).read_text(), name, r.trace)
    assert c.conforms, c.message


def test_servo_drives_the_joint_to_its_set_point() -> None:
    r = example("servo")
    joint = r.world.joints[1]
    assert r.status == "ok" and 8 < r.time < 30
    assert abs(joint.angle - 1.0) < 0.005 and abs(joint.speed) < 0.005
    peak = max(a for _, a, _ in joint.history)
    assert 1.05 < peak < 1.5  # an underdamped servo overshoots, then settles
    assert joint.torque == 0.0  # Jmot was killed and stopped its motor


def test_servo_follows_a_new_set_point() -> None:
    r = example("servo-track")
    assert (r.status, r.time) == ("ok", 40.0)
    assert abs(r.world.joints[1].angle + 0.5) < 0.01


def test_acquire_locates_and_grasps_objects() -> None:
    r = example("acquire")
    table = r.world
    assert r.status == "ok"
    assert {t.id: t.where for t in table.things.values()} == {
        "cup-1": "bin", "box-1": "bin", "cup-2": "bin"}
    assert [what for _, what in table.log][:2] == ["grasped cup-1", "stowed cup-1"]
    notes = [e["message"] for e in r.trace.of_kind("note")]
    assert notes == ["abort: no ball on the table"]  # Locate["ball"] aborted


def test_compliant_move_goal_and_invariant() -> None:
    contact = example("compliant-29-contact")
    assert contact.status == "ok" and contact.world.height == 0.0
    blocked = example("compliant-29-obstacle")
    assert blocked.status == "abort" and blocked.world.obstacle_at is not None
    dangling = example("compliant-14-dangling")
    # (14): the goal ends GT ## T, and IT is left running: the paper's point for (29)
    assert dangling.status == "running" and dangling.world.height == 0.0
    alive = {e["id"] for e in dangling.trace.of_kind("end") if e["status"] == "stopped"}
    it = [c for c in dangling.trace.of_kind("create") if c["name"] == "IT"]
    assert it and it[0]["id"] in alive


@pytest.mark.parametrize("name", ["machine-24", "machine-25"])
def test_button_and_light(name: str) -> None:
    r = example(name)
    assert (r.status, r.time) == ("ok", 8.0)
    assert r.world.lit == [(5.0, 8.0)]  # held 2..5, so lit for 3 after release
    _conforms("machine.rs", r.trace.header["definition"], r)


def test_both_machines_behave_the_same_and_25_has_one_button() -> None:
    a, b = example("machine-24"), example("machine-25")
    assert a.outputs == b.outputs and a.world.lit == b.world.lit
    assert sum(1 for c in b.trace.of_kind("create") if c["name"] == "Button") == 1


def test_sleeper_radio() -> None:
    r26 = example("sleeper-26")
    assert (r26.status, r26.world.played) == ("ok", [(2.0, 6.0)])
    _conforms("sleeper.rs", "Sleeper26", r26)
    r30 = example("sleeper-30")
    # pressed at 2 (plays 4), at 9 (plays), at 12 (resets), at 14 (knob now 6)
    assert r30.world.played == [(2.0, 6.0), (9.0, 12.0), (14.0, 20.0)]
    _conforms("sleeper.rs", "Sleeper30", r30)


def test_alarm_clock() -> None:
    r = example("alarm")
    assert (r.status, r.time) == ("ok", 30.0)
    assert r.world.rang == [(5.0, 7.0), (12.0, 14.0), (19.0, 21.0), (26.0, 28.0)]
    _conforms("alarm.rs", "Alarm", r)


def test_tray_lines_with_one_and_two_robots() -> None:
    one, two = example("trays-35"), example("trays-36")
    assert len(one.world.done) == len(two.world.done) == 12
    assert one.status == two.status == "abort"  # the feed is over
    assert two.time < one.time  # two robots finish the day's trays sooner
    robots = {r for _, _, r in two.world.done}
    assert robots == {"r1", "r2"}
    # with one robot, assemblies never overlap
    spans = sorted((c["t"], e["t"]) for c in one.trace.of_kind("create")
                   if c["name"] == "Assemble"
                   for e in one.trace.of_kind("end") if e["id"] == c["id"])
    assert all(a_end <= b_start for (_, a_end), (b_start, _) in itertools.pairwise(spans))


def test_every_example_runs_with_one_command(tmp_path: Path) -> None:
    r = run_file(ROBOTS / "alarm.rs", "Alarm", schemas=str(ROBOTS / "alarm.py"))
    assert r.status == "ok"
    rows = run_examples(tmp_path, names=["machine-24", "alarm"], formats=("svg",))
    assert [(n, s) for n, s, _, _ in rows] == [("machine-24", "ok"), ("alarm", "ok")]
    assert (tmp_path / "alarm.svg").read_text().startswith("<?xml")
