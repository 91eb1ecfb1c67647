<?xml version="1.0"?>
<!-- A robot fetches a cup from the next room: it opens the door (or finds it open),
     drives through, grasps the cup with a few tries, and comes back.  Written for
     robotschemas: rs analyze examples/bt/fetch.xml Fetch -->
<root BTCPP_format="4" main_tree_to_execute="Fetch">
  <BehaviorTree ID="Fetch">
    <Sequence name="fetch">
      <SubTree ID="ThroughDoor" side="{kitchen}"/>
      <Timeout msec="3000">
        <RetryUntilSuccessful num_attempts="3">
          <Sequence name="grasp">
            <DetectCup cup="{cup}"/>
            <Grasp cup="{cup}"/>
          </Sequence>
        </RetryUntilSuccessful>
      </Timeout>
      <ForceSuccess>
        <Say text="got it"/>
      </ForceSuccess>
      <SubTree ID="ThroughDoor" side="{hall}"/>
      <Delay delay_msec="200">
        <AlwaysSuccess/>
      </Delay>
    </Sequence>
  </BehaviorTree>

  <BehaviorTree ID="ThroughDoor">
    <Sequence>
      <Fallback name="open">
        <IsDoorOpen/>
        <RetryUntilSuccessful num_attempts="2">
          <OpenDoor/>
        </RetryUntilSuccessful>
        <Sequence name="push">
          <Inverter>
            <IsDoorLocked/>
          </Inverter>
          <PushDoor/>
        </Sequence>
        <ForceFailure>
          <Say text="the door stays shut"/>
        </ForceFailure>
      </Fallback>
      <DriveThrough target="{side}"/>
      <Sleep msec="500"/>
    </Sequence>
  </BehaviorTree>
</root>
