<root BTCPP_format="4" main_tree_to_execute="Main">
    <BehaviorTree ID="Main">
        <RetryUntilSuccessful num_attempts="2">
            <Sequence>
                <Fallback>
                    <Action ID="B" />
                    <Action ID="A" />
                </Fallback>
                <Condition ID="Isy" />
            </Sequence>
        </RetryUntilSuccessful>
    </BehaviorTree>
    <TreeNodesModel>
        <SubTree ID="Main" conditions="x y" />
        <Action ID="B" pre="x" post="y" />
        <Action ID="A" pre="" post="x" />
        <Condition ID="Isy" literal="y" />
    </TreeNodesModel>
</root>
