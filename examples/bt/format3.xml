<?xml version="1.0"?>
<!-- The same kind of tree in BehaviorTree.CPP's format 3 (no BTCPP_format, explicit
     <Action ID=...>, SequenceStar).  Written for robotschemas. -->
<root main_tree_to_execute="Greet">
  <BehaviorTree ID="Greet">
    <SequenceStar>
      <Condition ID="IsPersonNear"/>
      <Action ID="Say" text="hello"/>
      <Decorator ID="Inverter">
        <Condition ID="IsBusy"/>
      </Decorator>
      <Action ID="WaveHand"/>
    </SequenceStar>
  </BehaviorTree>
</root>
