<root BTCPP_format="4" main_tree_to_execute="Main">
    <BehaviorTree ID="Main">
        <ParallelAll max_failures="2">
            <Action ID="A" />
            <Action ID="B" />
            <Action ID="C" />
        </ParallelAll>
    </BehaviorTree>
    <TreeNodesModel>
        <SubTree ID="Main" goal="y" />
        <Action ID="A" pre="a" post="x" />
        <Action ID="B" pre="b" post="" />
        <Action ID="C" pre="" post="y" />
    </TreeNodesModel>
</root>
