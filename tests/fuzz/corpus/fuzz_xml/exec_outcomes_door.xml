<root BTCPP_format="4" main_tree_to_execute="Main">
    <BehaviorTree ID="Main">
        <Sequence>
            <Fallback>
                <Condition ID="NotLocked" />
                <RetryUntilSuccessful num_attempts="2">
                    <Action ID="Unlock" />
                </RetryUntilSuccessful>
            </Fallback>
            <Action ID="Open" />
        </Sequence>
    </BehaviorTree>
    <TreeNodesModel>
        <SubTree ID="Main" conditions="Locked HasKey" />
        <Action ID="Unlock" pre="HasKey" post="!Locked" may_fail="true" />
        <Action ID="Open" pre="!Locked" post="" />
        <Condition ID="NotLocked" literal="!Locked" />
    </TreeNodesModel>
</root>
