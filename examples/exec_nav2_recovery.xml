<root BTCPP_format="4" main_tree_to_execute="Main">
    <BehaviorTree ID="Main">
        <RecoveryNode number_of_retries="3" name="NavigateRecovery">
            <Action ID="FollowPath" />
            <RoundRobin wrap_around="true" name="RecoveryActions">
                <Action ID="ClearCostmap" />
                <Action ID="Spin" />
                <Action ID="BackUp" />
            </RoundRobin>
        </RecoveryNode>
    </BehaviorTree>
    <TreeNodesModel>
        <SubTree ID="Main" conditions="MapClear Blocked AtGoal" goal="AtGoal" />
        <Action ID="FollowPath" pre="MapClear !Blocked" post="AtGoal" />
        <Action ID="ClearCostmap" pre="" post="MapClear" />
        <Action ID="Spin" pre="" post="" />
        <Action ID="BackUp" pre="" post="!Blocked" />
        <Control ID="RecoveryNode" kind="recovery" />
        <Control ID="RoundRobin" kind="round_robin" />
    </TreeNodesModel>
</root>
