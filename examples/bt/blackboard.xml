<?xml version="1.0"?>
<!-- A pick-and-place cell whose tree keeps its own state on the blackboard: scripts,
     conditions, pre- and post-conditions.  The entries mode, tries and done have finite
     sets of values, so the analysis evaluates every script.  Written for robotschemas. -->
<root BTCPP_format="4" main_tree_to_execute="Cell">
  <BehaviorTree ID="Cell">
    <Sequence>
      <SetBlackboard value="auto" output_key="mode"/>
      <Script code="tries := 0; done := false"/>
      <RunOnce then_skip="true">
        <Calibrate/>
      </RunOnce>
      <RetryUntilSuccessful num_attempts="3">
        <SequenceWithMemory>
          <Script code="tries := tries &lt; 2 ? tries + 1 : 2"/>
          <Pick _failureIf="mode == 'manual'"/>
          <Place _onSuccess="done := true" _post="mode := 'auto'"/>
        </SequenceWithMemory>
      </RetryUntilSuccessful>
      <Switch3 variable="{mode}" case_1="auto" case_2="manual" case_3="off">
        <ScriptCondition code="done"/>
        <AlwaysFailure/>
        <AlwaysFailure/>
        <AlwaysFailure/>
      </Switch3>
      <Precondition if="tries &lt;= 2" else="FAILURE">
        <Report _skipIf="!done"/>
      </Precondition>
      <Sleep msec="200" _while="done"/>
      <UnsetBlackboard key="tries"/>
      <Switch2 variable="low" case_1="high" case_2="low">
        <AlwaysFailure/>
        <AlwaysSuccess/>
        <AlwaysFailure/>
      </Switch2>
      <Switch4 variable="c" case_1="a" case_2="b" case_3="c" case_4="d">
        <AlwaysFailure/><AlwaysFailure/><AlwaysSuccess/><AlwaysFailure/><AlwaysFailure/>
      </Switch4>
      <Switch5 variable="e" case_1="a" case_2="b" case_3="c" case_4="d" case_5="e">
        <AlwaysFailure/><AlwaysFailure/><AlwaysFailure/><AlwaysFailure/><AlwaysSuccess/>
        <AlwaysFailure/>
      </Switch5>
      <Switch6 variable="z" case_1="a" case_2="b" case_3="c" case_4="d" case_5="e"
               case_6="f">
        <AlwaysFailure/><AlwaysFailure/><AlwaysFailure/><AlwaysFailure/><AlwaysFailure/>
        <AlwaysFailure/><AlwaysSuccess/>
      </Switch6>
      <AlwaysSuccess _successIf="done" _onFailure="done := false"/>
    </Sequence>
  </BehaviorTree>
</root>
