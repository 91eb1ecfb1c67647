<?xml version="1.0"?>
<!-- The custom nodes of dock.xml, as a TreeNodesModel (like Nav2's
     nav2_tree_nodes.xml). -->
<root BTCPP_format="4">
  <TreeNodesModel>
    <Action ID="ComputePathToDock">
      <input_port name="goal" type="geometry_msgs::msg::PoseStamped"/>
      <output_port name="path" type="nav_msgs::msg::Path"/>
    </Action>
    <Condition ID="IsPathValid">
      <input_port name="path" type="nav_msgs::msg::Path"/>
    </Condition>
    <Action ID="FollowPath">
      <input_port name="path" type="nav_msgs::msg::Path"/>
      <input_port name="controller_id" type="std::string" default="FollowPath"/>
    </Action>
    <Action ID="AlignWithDock"/>
    <Condition ID="GoalUpdated"/>
    <Action ID="ClearCostmap"/>
    <Action ID="Spin"><input_port name="angle" type="double" default="1.57"/></Action>
    <Action ID="WaitFor"><input_port name="duration" type="double" default="1.0"/></Action>
    <Action ID="BackUp"><input_port name="distance" type="double" default="0.15"/></Action>
    <Control ID="PipelineSequence"/>
    <Control ID="RecoveryNode"><input_port name="number_of_retries" type="int" default="1"/></Control>
    <Control ID="RoundRobin"/>
    <Decorator ID="RateController"><input_port name="hz" type="double" default="10"/></Decorator>
    <Decorator ID="DistanceController"><input_port name="distance" type="double" default="1.0"/></Decorator>
    <Decorator ID="GoalUpdatedController"/>
    <Decorator ID="PathLongerOnApproach"/>
  </TreeNodesModel>
</root>
