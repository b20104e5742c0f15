<root BTCPP_format="4" main_tree_to_execute="Main">
    <BehaviorTree ID="Main">
        <RecoveryNode number_of_retries="1" name="NavigateRecovery">
            <PipelineSequence name="NavigateWithReplanning">
                <RecoveryNode number_of_retries="1" name="ComputePathToPose">
                    <Action ID="ComputePathToPose" />
                    <Action ID="ClearGlobalCostmap" />
                </RecoveryNode>
                <RecoveryNode number_of_retries="1" name="FollowPath">
                    <Action ID="FollowPath" />
                    <Action ID="ClearLocalCostmap" />
                </RecoveryNode>
            </PipelineSequence>
            <Action ID="BackUp" />
        </RecoveryNode>
    </BehaviorTree>
    <TreeNodesModel>
        <SubTree ID="Main" conditions="MapClear HavePath Blocked AtGoal" goal="AtGoal" />
        <Action ID="ComputePathToPose" pre="MapClear" post="HavePath" may_fail="true" />
        <Action ID="ClearGlobalCostmap" pre="" post="MapClear" />
        <Action ID="FollowPath" pre="HavePath !Blocked" post="AtGoal" may_fail="true" post_fail="Blocked" />
        <Action ID="ClearLocalCostmap" pre="" post="" />
        <Action ID="BackUp" pre="" post="!Blocked" />
        <Control ID="RecoveryNode" kind="recovery" />
        <Control ID="PipelineSequence" kind="pipeline_sequence" />
    </TreeNodesModel>
</root>
