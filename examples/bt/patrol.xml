<?xml version="1.0"?>
<!-- A patrol robot: it patrols while its battery lasts and docks to charge otherwise;
     an intruder sets off the siren.  Sweep, a second tree, cleans while it checks the
     way is clear.  Written for robotschemas. -->
<root BTCPP_format="4" main_tree_to_execute="Patrol">
  <BehaviorTree ID="Patrol">
    <ReactiveFallback name="guard">
      <ReactiveSequence name="alarm">
        <IntruderSeen/>
        <Parallel success_count="1" failure_count="2">
          <Siren/>
          <Sleep msec="200"/>
        </Parallel>
      </ReactiveSequence>
      <WhileDoElse name="battery">
        <BatteryOk/>
        <Repeat num_cycles="2">
          <GoTo place="A"/>
        </Repeat>
        <IfThenElse name="charge">
          <AtDock/>
          <Charge/>
          <GoTo place="dock"/>
        </IfThenElse>
      </WhileDoElse>
    </ReactiveFallback>
  </BehaviorTree>

  <BehaviorTree ID="Sweep">
    <Repeat num_cycles="2">
      <ParallelAll max_failures="2">
        <Vacuum/>
        <Sleep msec="300"/>
        <KeepRunningUntilFailure>
          <PathClear/>
        </KeepRunningUntilFailure>
      </ParallelAll>
    </Repeat>
  </BehaviorTree>
</root>
