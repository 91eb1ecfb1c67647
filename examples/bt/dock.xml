<?xml version="1.0"?>
<!-- A Nav2-style tree: replan while driving to the dock, recover with a round robin
     of recovery actions.  Its custom nodes are declared in dock_models.xml:
     rs analyze examples/bt/dock.xml GoToDock, with the models file dock_models.xml.
     Written for robotschemas from Nav2's documented node set. -->
<root BTCPP_format="4" main_tree_to_execute="GoToDock">
  <BehaviorTree ID="GoToDock">
    <RecoveryNode number_of_retries="2" name="dock_with_retries">
      <PipelineSequence name="plan_and_drive">
        <RateController hz="1.0">
          <ComputePathToDock goal="{dock}" path="{path}"/>
        </RateController>
        <ReactiveSequence>
          <GoalUpdatedController>
            <IsPathValid path="{path}"/>
          </GoalUpdatedController>
          <FollowPath path="{path}"/>
        </ReactiveSequence>
        <DistanceController distance="0.5">
          <AlignWithDock/>
        </DistanceController>
      </PipelineSequence>
      <ReactiveFallback name="recovery">
        <GoalUpdated/>
        <RoundRobin name="recovery_actions">
          <ClearCostmap/>
          <PathLongerOnApproach>
            <Spin angle="1.57"/>
          </PathLongerOnApproach>
          <WaitFor duration="2.0"/>
          <BackUp distance="0.3"/>
        </RoundRobin>
      </ReactiveFallback>
    </RecoveryNode>
  </BehaviorTree>
</root>
