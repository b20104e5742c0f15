<?xml version="1.0"?>
<!--
  A navigator in the style of Nav2's navigate_to_pose_w_replanning_and_recovery.xml: plan a path
  (clearing the global costmap once if planning fails), follow it (clearing the local costmap
  once if following fails), and when navigation fails, recover unless the goal was updated.

  Nav2's own control and decorator nodes are declared in <TreeNodesModel>: PipelineSequence,
  RecoveryNode and RoundRobin by their kinds (pipeline_sequence, recovery, round_robin: each
  as its source in Nav2 does); RateController ticks its child on the first tick (a pass).
  RecoveryNode (number_of_retries n) ticks its first child, and when it fails the second (the
  recovery), and if that succeeds the first again, at most n + 1 times in all; RoundRobin goes
  on, at each of its ticks, with the child after the one that returned last.

  Worked by hand, from an initial state (nothing returns RUNNING):
  - ComputePathToPose needs MapClear and gives HavePath; if MapClear is false, its recovery
    ClearEntireCostmap (no precondition) makes MapClear and the planner runs again. So the
    planning branch always succeeds and leaves HavePath and MapClear.
  - FollowPath needs HavePath, MapClear and !Blocked and gives AtGoal; its recovery clears the
    costmap again, which does not unblock: FollowPath succeeds iff !Blocked.
  - So NavigateWithReplanning succeeds iff !Blocked. When it fails (Blocked), the recovery
    fallback: GoalUpdated? succeeds iff GoalUpdated, which makes the outer RecoveryNode retry
    navigation, Blocked still, until the two retries are spent: Failure; if !GoalUpdated, the
    RoundRobin's first child ClearingActions succeeds at the first retry and Spin at the second
    (it keeps its index), neither unblocks, and navigation fails twice more. Either way
    Blocked fails.
  - R_exec = !Blocked, and the goal AtGoal holds then.
-->
<root BTCPP_format="4" main_tree_to_execute="NavigateToPose">
  <BehaviorTree ID="NavigateToPose">
    <RecoveryNode number_of_retries="2" name="NavigateRecovery">
      <PipelineSequence name="NavigateWithReplanning">
        <RateController hz="1.0">
          <RecoveryNode number_of_retries="1" name="ComputePathToPose">
            <ComputePathToPose goal="{goal}" path="{path}" planner_id="GridBased"/>
            <ClearEntireCostmap name="ClearGlobalCostmap-Context" service_name="global_costmap/clear_entirely_global_costmap"/>
          </RecoveryNode>
        </RateController>
        <RecoveryNode number_of_retries="1" name="FollowPath">
          <FollowPath path="{path}" controller_id="FollowPath"/>
          <ClearEntireCostmap name="ClearLocalCostmap-Context" service_name="local_costmap/clear_entirely_local_costmap"/>
        </RecoveryNode>
      </PipelineSequence>
      <ReactiveFallback name="RecoveryFallback">
        <GoalUpdated/>
        <RoundRobin name="RecoveryActions">
          <Sequence name="ClearingActions">
            <ClearEntireCostmap name="ClearLocalCostmap-Subtree"/>
            <ClearEntireCostmap name="ClearGlobalCostmap-Subtree"/>
          </Sequence>
          <Spin spin_dist="1.57"/>
          <Wait wait_duration="5"/>
          <BackUp backup_dist="0.30" backup_speed="0.05"/>
        </RoundRobin>
      </ReactiveFallback>
    </RecoveryNode>
  </BehaviorTree>
  <TreeNodesModel>
    <SubTree ID="NavigateToPose" goal="AtGoal"/>
    <Control ID="PipelineSequence" kind="pipeline_sequence"/>
    <Decorator ID="RateController" kind="pass"/>
    <Control ID="RecoveryNode" kind="recovery"/>
    <Control ID="RoundRobin" kind="round_robin"/>
    <Action ID="ComputePathToPose" pre="MapClear" post="HavePath"/>
    <Action ID="ClearEntireCostmap" pre="" post="MapClear"/>
    <Action ID="FollowPath" pre="HavePath MapClear !Blocked" post="AtGoal"/>
    <Action ID="Spin" pre="" post=""/>
    <Action ID="Wait" pre="" post=""/>
    <Action ID="BackUp" pre="" post=""/>
    <Condition ID="GoalUpdated" literal="GoalUpdated"/>
  </TreeNodesModel>
</root>
