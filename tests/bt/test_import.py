"""The importer: every node type imported and analysed (outcomes checked by hand),
formats 3 and 4, subtrees with remapping, models files, control libraries, the
blackboard, and every located error."""

from __future__ import annotations

from typing import Any

import pytest

from robotschemas.bt.importer import import_program, import_tree
from robotschemas.errors import RSError, RSSyntaxError
from robotschemas.loader import explore_definition, translate
from robotschemas.semantics.analysis import Analysis, analyse

from .helpers import wrap


def outcome(tree: str, options: dict[str, Any] | None = None, name: str = "T") -> Analysis:
    text = translate("t.xml", wrap(tree), options or {})
    return analyse(explore_definition(text, name))


def answers(tree: str, **options: Any) -> tuple[bool | None, bool | None, bool | None]:
    a = outcome(tree, options)
    assert a.complete
    return a.can_succeed, a.can_abort, a.must_terminate


# (tree, can succeed, can abort, must terminate), checked by hand
CASES = [
    ("<AlwaysSuccess/>", True, False, True),
    ("<AlwaysFailure/>", False, True, True),
    # a Sequence of a success and a failure cannot succeed
    ("<Sequence><AlwaysSuccess/><AlwaysFailure/></Sequence>", False, True, True),
    ("<Sequence><AlwaysSuccess/><Sleep msec='200'/></Sequence>", True, False, True),
    # a Fallback of a failure and a success cannot fail
    ("<Fallback><AlwaysFailure/><AlwaysSuccess/></Fallback>", True, False, True),
    ("<Fallback><AlwaysFailure/><AlwaysFailure/></Fallback>", False, True, True),
    ("<SequenceWithMemory><AlwaysSuccess/><AlwaysFailure/></SequenceWithMemory>",
     False, True, True),
    ("<ReactiveSequence><AlwaysSuccess/><Sleep msec='300'/></ReactiveSequence>",
     True, False, True),
    ("<ReactiveSequence><AlwaysFailure/><Sleep msec='300'/></ReactiveSequence>",
     False, True, True),
    ("<ReactiveFallback><AlwaysFailure/><Sleep msec='300'/></ReactiveFallback>",
     True, False, True),
    ("<ReactiveFallback><AlwaysFailure/><AlwaysFailure/></ReactiveFallback>",
     False, True, True),
    ("<Parallel success_count='1' failure_count='1'><Sleep msec='100'/>"
     "<Sleep msec='300'/></Parallel>", True, False, True),
    ("<Parallel><Sleep msec='100'/><AlwaysFailure/></Parallel>", False, True, True),
    ("<Parallel success_count='-1' failure_count='2'><AlwaysFailure/><AlwaysSuccess/>"
     "<AlwaysSuccess/></Parallel>", False, True, True),
    ("<Parallel success_count='2' failure_count='2'><AlwaysFailure/><AlwaysSuccess/>"
     "<AlwaysSuccess/></Parallel>", True, False, True),
    ("<Parallel success_count='-2' failure_count='-1'><AlwaysFailure/><AlwaysSuccess/>"
     "<AlwaysSuccess/></Parallel>", True, False, True),
    ("<ParallelAll max_failures='2'><AlwaysFailure/><AlwaysSuccess/>"
     "<Sleep msec='100'/></ParallelAll>", True, False, True),
    ("<ParallelAll max_failures='2'><AlwaysFailure/><AlwaysFailure/>"
     "<Sleep msec='100'/></ParallelAll>", False, True, True),
    ("<ParallelAll><AlwaysSuccess/><AlwaysFailure/></ParallelAll>", False, True, True),
    ("<IfThenElse><AlwaysSuccess/><AlwaysFailure/><AlwaysSuccess/></IfThenElse>",
     False, True, True),
    ("<IfThenElse><AlwaysFailure/><AlwaysFailure/><AlwaysSuccess/></IfThenElse>",
     True, False, True),
    ("<IfThenElse><AlwaysFailure/><AlwaysSuccess/></IfThenElse>", False, True, True),
    ("<WhileDoElse><AlwaysSuccess/><Sleep msec='200'/><AlwaysFailure/></WhileDoElse>",
     True, False, True),
    ("<WhileDoElse><AlwaysFailure/><Sleep msec='200'/><AlwaysFailure/></WhileDoElse>",
     False, True, True),
    ("<Switch2 variable='b' case_1='a' case_2='b'><AlwaysFailure/><AlwaysSuccess/>"
     "<AlwaysFailure/></Switch2>", True, False, True),
    ("<Switch3 variable='z' case_1='a' case_2='b' case_3='c'><AlwaysSuccess/>"
     "<AlwaysSuccess/><AlwaysSuccess/><AlwaysFailure/></Switch3>", False, True, True),
    ("<Inverter><AlwaysSuccess/></Inverter>", False, True, True),
    ("<Inverter><AlwaysFailure/></Inverter>", True, False, True),
    ("<ForceSuccess><AlwaysFailure/></ForceSuccess>", True, False, True),
    ("<ForceFailure><AlwaysSuccess/></ForceFailure>", False, True, True),
    ("<Repeat num_cycles='3'><Sleep msec='100'/></Repeat>", True, False, True),
    ("<Repeat num_cycles='-1'><Sleep msec='100'/></Repeat>", False, False, False),
    ("<Repeat num_cycles='2'><AlwaysFailure/></Repeat>", False, True, True),
    ("<RetryUntilSuccessful num_attempts='3'><AlwaysFailure/></RetryUntilSuccessful>",
     False, True, True),
    ("<KeepRunningUntilFailure><AlwaysFailure/></KeepRunningUntilFailure>",
     False, True, True),
    ("<RunOnce><AlwaysFailure/></RunOnce>", False, True, True),
    ("<Timeout msec='200'><Sleep msec='300'/></Timeout>", False, True, True),
    ("<Timeout msec='300'><Sleep msec='200'/></Timeout>", True, False, True),
    ("<Delay delay_msec='500'><AlwaysFailure/></Delay>", False, True, True),
    ("<Precondition if='false'><AlwaysSuccess/></Precondition>", False, True, True),
    ("<Precondition if='1 == 1'><AlwaysSuccess/></Precondition>", True, False, True),
    ("<Precondition if='false' else='SUCCESS'><AlwaysFailure/></Precondition>",
     True, False, True),
    ("<Sleep msec='250'/>", True, False, True),
    ("<Sequence><Script code=\"x := 1\"/><ScriptCondition code='x == 1'/></Sequence>",
     True, False, True),
    ("<Sequence><Script code=\"x := 1\"/><ScriptCondition code='x == 2'/></Sequence>",
     False, True, True),
    ("<Sequence><SetBlackboard value='ready' output_key='st'/>"
     "<ScriptCondition code=\"st == 'ready'\"/></Sequence>", True, False, True),
    ("<Sequence><SetBlackboard value='1' output_key='a'/><UnsetBlackboard key='a'/>"
     "<ScriptCondition code='a == 1'/></Sequence>", False, True, True),
    ("<Sequence><Script code='x := 1'/><AlwaysFailure _skipIf='x == 1'/></Sequence>",
     True, False, True),
    ("<Sequence><Script code='x := 1'/><AlwaysSuccess _failureIf='x == 1'/></Sequence>",
     False, True, True),
    ("<Sequence><Script code='x := 1'/><AlwaysFailure _successIf='x &gt; 0'/></Sequence>",
     True, False, True),
    ("<Sequence><Script code='go := true'/><Sleep msec='300' _while='go'/></Sequence>",
     True, False, True),
    ("<Sequence><Script code='x := 0'/><AlwaysSuccess _onSuccess='x := 7'/>"
     "<ScriptCondition code='x == 7'/></Sequence>", True, False, True),
    ("<Sequence><Script code='x := 0'/><ForceSuccess><AlwaysFailure _onFailure='x := 3'"
     " _post='y := x'/></ForceSuccess><ScriptCondition code='y == 3'/></Sequence>",
     True, False, True),
    # x -= 1 in a loop has no finite set of values: the entry is abstract
    ("<Sequence><Script code='n := 2'/><Repeat num_cycles='2'><Script code='n -= 1'/>"
     "</Repeat><ScriptCondition code='n == 0'/></Sequence>", True, True, True),
]


@pytest.mark.parametrize(("tree", "ok", "abort", "terminates"), CASES)
def test_outcomes_by_hand(tree: str, ok: bool, abort: bool, terminates: bool) -> None:
    assert answers(tree) == (ok, abort, terminates)


def test_every_builtin_node_is_covered_by_the_hand_checked_cases() -> None:
    from robotschemas.bt.nodes import BUILTIN

    seen = " ".join(c[0] for c in CASES)
    aliases = {"SequenceStar", "RetryUntilSuccesful", "SubTree", "SubTreePlus",
               "Switch4", "Switch5", "Switch6"}
    missing = [n for n in BUILTIN if f"<{n}" not in seen and n not in aliases]
    assert missing == []


def test_retry_of_an_always_failing_leaf_terminates_and_cannot_succeed() -> None:
    tree = "<RetryUntilSuccessful num_attempts='4'><Fail/></RetryUntilSuccessful>"
    assert answers(tree, leaf_model=["Fail=failure"]) == (False, True, True)


def test_keep_running_of_an_always_succeeding_leaf_need_not_terminate() -> None:
    tree = "<KeepRunningUntilFailure><Ok/></KeepRunningUntilFailure>"
    assert answers(tree, leaf_model=["Ok=success"]) == (False, False, False)


def test_an_abstract_leaf_may_succeed_fail_or_run() -> None:
    # it may also run for ever: time passing while it runs is waiting, not a loop of
    # activity, so "must terminate" holds (docs/bt.md)
    assert answers("<Move/>") == (True, True, True)
    assert outcome("<Move/>").stuck_trace is None
    assert answers("<Move/>", leaf_model=["action=instant"]) == (True, True, True)
    assert answers("<Move/>", leaf_model=["Move=success"]) == (True, False, True)


def test_leaf_model_by_category_needs_a_model() -> None:
    models = {"IsOk": "Condition"}
    tree = wrap("<Sequence><IsOk/><Move/></Sequence>")
    text = translate("t.xml", tree.replace(
        "</root>", '<TreeNodesModel><Condition ID="IsOk"/><Action ID="Move"/>'
        "</TreeNodesModel></root>"), {"leaf_model": ["condition=instant"]})
    assert "automaton IsOk" in text and "schema Move" in text and models


def test_format_3_wrappers_and_sequence_star() -> None:
    xml = ('<root main_tree_to_execute="M"><BehaviorTree ID="M"><SequenceStar>'
           '<Action ID="Say" message="hi"/><Condition ID="Check"/></SequenceStar>'
           "</BehaviorTree></root>")
    text = translate("t3.xml", xml, {})
    assert 'Say[message = "hi"]' in text
    prog = import_program("t3.xml", xml, {})
    assert prog.leaves["Check"].category == "Condition"
    assert analyse(explore_definition(text, "M")).can_succeed


def test_subtree_with_remapping_autoremap_and_literals() -> None:
    xml = ('<root BTCPP_format="4" main_tree_to_execute="Main">'
           '<BehaviorTree ID="Main"><Sequence>'
           '<Script code="ready := 1"/>'
           '<SubTree ID="Check" flag="{ready}"/>'
           '<SubTree ID="Check" flag="2"/>'
           '<SubTree ID="Use" _autoremap="true"/>'
           "</Sequence></BehaviorTree>"
           '<BehaviorTree ID="Check"><ScriptCondition code="flag != 0"/></BehaviorTree>'
           '<BehaviorTree ID="Use"><Mover target="{ready}" other="{mine}"/></BehaviorTree>'
           "</root>")
    text = translate("s.xml", xml, {})
    assert 'Mover[target = "{ready}", other = "{mine}"]' in text
    a = analyse(explore_definition(text, "Main"))
    assert (a.can_succeed, a.can_abort) == (True, True)  # the Mover may fail
    # both uses of Check succeed: ready is 1, and the literal 2 is the entry's value
    safe = translate("s.xml", xml.replace("<Mover", "<AlwaysSuccess").replace(
        ' target="{ready}" other="{mine}"', ""), {})
    assert analyse(explore_definition(safe, "Main")).can_abort is False
    # the subtree alone: 'flag' is never written there, so its script is abstract
    b = analyse(explore_definition(text, "Check"))
    assert (b.can_succeed, b.can_abort) == (True, True)


def test_subtree_remapping_without_autoremap_keeps_entries_private() -> None:
    xml = ('<root BTCPP_format="4"><BehaviorTree ID="Main"><Sequence>'
           '<Script code="x := 1"/><SubTree ID="S"/></Sequence></BehaviorTree>'
           '<BehaviorTree ID="S"><Use v="{x}"/></BehaviorTree></root>')
    text = translate("s.xml", xml, {})
    assert 'Use[v = "{Main_S.x}"]' in text


def test_a_subtree_that_includes_itself_is_an_error() -> None:
    xml = ('<root BTCPP_format="4"><BehaviorTree ID="A"><SubTree ID="B"/></BehaviorTree>'
           '<BehaviorTree ID="B"><Sequence><SubTree ID="A"/></Sequence></BehaviorTree>'
           "</root>")
    with pytest.raises(RSSyntaxError, match=r"includes itself \(A -> B -> A\)") as e:
        import_tree("r.xml", xml, {})
    assert (e.value.span.line, e.value.span.col) == (1, 108)


def test_models_file_gives_ports_and_defaults(tmp_path: Any) -> None:
    models = tmp_path / "m.xml"
    models.write_text('<root BTCPP_format="4"><TreeNodesModel>'
                      '<Action ID="Go"><input_port name="speed" default="0.5"/>'
                      '<input_port name="goal"/></Action></TreeNodesModel></root>')
    text = translate("t.xml", wrap('<Go goal="{g}"/>'), {"models": [str(models)]})
    assert "schema Go[speed, goal]" in text
    assert 'Go[speed = 0.5, goal = "{g}"]' in text
    with pytest.raises(RSSyntaxError, match="<Go> has no port 'spede' in its model") as e:
        translate("t.xml", wrap('<Go spede="1"/>'), {"models": [str(models)]})
    assert e.value.span.line == 3


def test_unknown_control_node_is_a_located_error() -> None:
    with pytest.raises(RSSyntaxError, match=r"unknown control node <MySeq> \(it has "
                       r"children\): give it in a control library with --controls") as e:
        import_tree("t.xml", wrap("<Sequence>\n  <MySeq><A/></MySeq></Sequence>"), {})
    assert (e.value.span.line, e.value.span.col) == (4, 3)


@pytest.mark.parametrize(("xml", "message", "line"), [
    ('<root BTCPP_format="4">\n<BehaviorTree ID="T">\n<Sequence>\n</BehaviorTree></root>',
     "malformed XML: mismatched tag", 4),
    ("<root><BehaviorTree ID='T'><A/></BehaviorTree>", "malformed XML: no element found",
     1),
    ('<?xml version="1.0"?>\n<!DOCTYPE r [<!ENTITY a "aaaa">]>\n<root/>', "refused", 2),
    ('<tree BTCPP_format="4"/>', "expected a <root> element, found <tree>", 1),
    ('<root BTCPP_format="5"/>', "unknown BTCPP_format '5'", 1),
    ('<root main_tree_to_execute="X"><BehaviorTree ID="T"><A/></BehaviorTree></root>',
     "main_tree_to_execute names 'X'", 1),
    ('<root><BehaviorTree ID="T"><A/><B/></BehaviorTree></root>',
     "must have exactly one root node, it has 2", 1),
    ('<root><BehaviorTree ID="T"><Inverter><A/><B/></Inverter></BehaviorTree></root>',
     "<Inverter> must have exactly one child, it has 2", 1),
    ('<root><BehaviorTree ID="T"><Repeat><A/></Repeat></BehaviorTree></root>',
     "<Repeat> needs the attribute num_cycles", 1),
    ('<root><BehaviorTree ID="T"><Timeout msec="{t}"><A/></Timeout></BehaviorTree></root>',
     "expected a whole number (blackboard values are not read here)", 1),
    ('<root><BehaviorTree ID="T"><SubTree ID="Nope"/></BehaviorTree></root>',
     "no <BehaviorTree> has that ID", 1),
    ('<root><BehaviorTree ID="T"><Parallel success_count="3"><A/></Parallel>'
     "</BehaviorTree></root>", "it can never succeed", 1),
    ('<root><BehaviorTree ID="T"><Script code="x := := 1"/></BehaviorTree></root>',
     "<Script> code=\"x := := 1\": unexpected ':='", 1),
    ('<root><BehaviorTree ID="T"><T/></BehaviorTree></root>',
     "has the name of a tree", 1),
])
def test_located_errors(xml: str, message: str, line: int) -> None:
    with pytest.raises(RSSyntaxError, match=message.replace("(", r"\(").replace(")", r"\)")
                       .replace("[", r"\[")) as e:
        import_tree("bad.xml", xml, {})
    assert e.value.span.file == "bad.xml"
    assert e.value.span.line == line


def test_bad_options_are_reported() -> None:
    with pytest.raises(RSError, match="bad --leaf-model 'x'"):
        import_tree("t.xml", wrap("<A/>"), {"leaf_model": ["x"]})
    with pytest.raises(RSError, match=r"cannot read the models file /nonexistent\.xml"):
        import_tree("t.xml", wrap("<A/>"), {"models": ["/nonexistent.xml"]})
    with pytest.raises(RSError, match="unknown importer option 'color'"):
        import_tree("t.xml", wrap("<A/>"), {"color": 1})


def test_names_are_made_rs_names_and_every_node_is_its_own_definition() -> None:
    text = translate("t.xml", wrap('<Parallel success_count="1"><Wait-For/><Wait-For/>'
                                   "<Sleep msec='100'/><Sleep msec='100'/></Parallel>"), {})
    assert "schema Wait_For" in text
    assert "T_L3_Wait_For = Wait_For" in text and "T_L3_Wait_For_2 = Wait_For" in text
    assert "T_L3_Sleep = DELAY[1]" in text and "T_L3_Sleep_2 = DELAY[1]" in text


def test_tick_ms_converts_time_attributes() -> None:
    text = translate("t.xml", wrap("<Sleep msec='250'/>"), {"tick_ms": 50})
    assert "DELAY[5]" in text
    text = translate("t.xml", wrap("<Sleep msec='250'/>"), {})
    assert "DELAY[3]" in text  # 2.5 units, rounded up


def test_abstract_scripts_when_leaves_write_the_entry() -> None:
    prog = import_program("t.xml", wrap('<Sequence><Find out="{x}"/>'
                                         "<ScriptCondition code='x == 1'/></Sequence>"), {})
    assert any("is abstract" in w for w in prog.warnings)
    assert answers('<Sequence><Find out="{x}"/><ScriptCondition code="x == 1"/></Sequence>',
                   leaf_model=["Find=success"]) == (True, True, True)


@pytest.mark.parametrize(("sequence", "ok", "abort"), [
    ("SequenceWithMemory", True, False), ("Sequence", False, True)])
def test_sequence_with_memory_resumes_at_the_failed_child(sequence: str, ok: bool,
                                                          abort: bool) -> None:
    # the first attempt fails at the second child, which is skipped from then on; the
    # retry goes on from there, so the first child runs once in all and x ends at 1.
    # A plain Sequence starts again at the first child: x ends at 2.
    tree = ("<Sequence><Script code='x := 0; tried := false'/>"
            f"<RetryUntilSuccessful num_attempts='2'><{sequence}>"
            "<Script code='x := x == 0 ? 1 : 2'/>"
            "<AlwaysFailure _skipIf='tried' _onFailure='tried := true'/>"
            f"</{sequence}></RetryUntilSuccessful>"
            "<ScriptCondition code='x == 1'/></Sequence>")
    assert answers(tree) == (ok, abort, True)


def test_nav2_controls_ship_and_user_controls_load(tmp_path: Any) -> None:
    tree = ('<RecoveryNode number_of_retries="1"><PipelineSequence><A/><B/></PipelineSequence>'
            '<RoundRobin><C/><D/></RoundRobin></RecoveryNode>')
    assert answers(tree, leaf_model=["action=success"]) == (True, False, True)
    assert answers(tree, leaf_model=["action=failure"]) == (False, True, True)
    lib = tmp_path / "lib.rs"
    lib.write_text("schema Child1\nschema Child2\n"
                   "// bt-default Twice n = 2\n"
                   "Twice[n] = Child1 : Child1 : Child2\n"
                   "Blink = DELAY[2]\n")
    text = translate("t.xml", wrap("<Twice><Blink/><AlwaysFailure/></Twice>"),
                     {"controls": [str(lib)]})
    assert "Blink = DELAY[2]" in text
    assert analyse(explore_definition(text, "T")).can_succeed is False
    with pytest.raises(RSSyntaxError, match=r"<Twice> takes 2 children"):
        translate("t.xml", wrap("<Twice><Blink/></Twice>"), {"controls": [str(lib)]})


def test_the_imported_program_gives_the_same_answers_as_the_xml(tmp_path: Any) -> None:
    from robotschemas.cli.main import main

    xml = tmp_path / "t.xml"
    xml.write_text(wrap("<Fallback><Move/><Inverter><Stuck/></Inverter></Fallback>"))
    out = tmp_path / "t.rs"
    assert main(["bt", "import", str(xml), "-o", str(out)]) == 0
    a = analyse(explore_definition(out.read_text(), "T"))
    b = analyse(explore_definition(translate(str(xml), xml.read_text(), {}), "T"))
    assert (a.states, a.can_succeed, a.can_abort, a.must_terminate) == \
        (b.states, b.can_succeed, b.can_abort, b.must_terminate)
