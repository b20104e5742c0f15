<root BTCPP_format="4" main_tree_to_execute="Main">
    <BehaviorTree ID="Main">
        <Parallel success_count="2" failure_count="1">
            <Action ID="Fetch" />
            <Action ID="Use" />
        </Parallel>
    </BehaviorTree>
    <TreeNodesModel>
        <SubTree ID="Main" conditions="k done" goal="done" />
        <Action ID="Fetch" pre="" post="k" />
        <Action ID="Use" pre="k" post="done" />
    </TreeNodesModel>
</root>
