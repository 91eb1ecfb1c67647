"""The paper's examples with their requirements (``examples/requirements.rs``): every
declared property holds, and the requirements are not vacuous: a plan changed so that
it breaks one is caught."""

from __future__ import annotations

from pathlib import Path

import pytest

from robotschemas.syntax.parser import parse_program
from robotschemas.verify import Property, declared, verify

PATH = Path(__file__).resolve().parents[2] / "examples" / "requirements.rs"
TEXT = PATH.read_text(encoding="utf-8")


def test_every_declared_requirement_holds() -> None:
    prog = parse_program(TEXT, str(PATH))
    props = declared(prog)
    assert {p.plan for p in props} == {"Plan29", "Alarm", "Machine25", "Plant36"}
    for plan in dict.fromkeys(p.plan for p in props):
        for v in verify(prog, plan, [p for p in props if p.plan == plan]).verdicts:
            assert v.holds is True and v.complete, v.prop.name


@pytest.mark.parametrize(("old", "new", "prop"), [
    # a move that ends by itself breaks "the move never ends the plan"
    ("T = DELAY[1] :; OUT[step, 1]", "T = DELAY[3] ; OUT[step, 1]", "MoveGoesOn"),
    # an assembly that always reports model 1 loses the trays of model 2
    ("Assemble[t, r] = DELAY[2] ; OUT[done, t] ; OUT[back, r]",
     "Assemble[t, r] = DELAY[2] ; OUT[done, 1] ; OUT[back, r]", "NoTrayLost"),
    # a longer sleep breaks the ring period
    ("Alarm = Repeater[5, 2] ## Bell", "Alarm = Repeater[6, 2] ## Bell", "Rings"),
    # the light first in ##: its end would end the machine, and it never ends
    ("Machine25 = IN[press]<t> : DELAY[t] ## IN[press]<t> : Light",
     "Machine25 = IN[press]<t> : Light ## IN[press]<t> : DELAY[t]", "OnePress"),
])
def test_a_broken_plan_is_caught(old: str, new: str, prop: str) -> None:
    assert old in TEXT
    prog = parse_program(TEXT.replace(old, new), str(PATH))
    (p,) = [p for p in declared(prog) if p.name == prop]
    (v,) = verify(prog, p.plan, [p]).verdicts
    assert v.holds is False and v.counterexample is not None


def test_the_race_the_demo_shows() -> None:
    (v,) = verify(TEXT, "Plan29", [Property(
        "race", "Plan29", "always (obstacle?_ -> eventually[<=0] @abort)")]).verdicts
    assert v.holds is False
    assert v.counterexample.prefix == ["contact?0", "obstacle?0", "tau"]
    assert v.counterexample.end_status == "ok"
