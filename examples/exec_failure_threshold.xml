<root BTCPP_format="4" main_tree_to_execute="Main">
    <BehaviorTree ID="Main">
        <Parallel success_count="2" failure_count="1">
            <Condition ID="Isa" />
            <Condition ID="Isb" />
            <Condition ID="Isc" />
        </Parallel>
    </BehaviorTree>
    <TreeNodesModel>
        <SubTree ID="Main" conditions="a b c" />
        <Condition ID="Isa" literal="a" />
        <Condition ID="Isb" literal="b" />
        <Condition ID="Isc" literal="c" />
    </TreeNodesModel>
</root>
