<root BTCPP_format="4" main_tree_to_execute="Main">
    <BehaviorTree ID="Main">
        <Sequence>
            <Parallel success_count="1" failure_count="2">
                <Action ID="A" />
                <Action ID="B" />
            </Parallel>
            <Condition ID="Isx" />
        </Sequence>
    </BehaviorTree>
    <TreeNodesModel>
        <SubTree ID="Main" conditions="a x" />
        <Action ID="A" pre="a" post="x" />
        <Action ID="B" pre="" post="!x" />
        <Condition ID="Isx" literal="x" />
    </TreeNodesModel>
</root>
