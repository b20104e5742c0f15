<root BTCPP_format="4" main_tree_to_execute="Main">
    <BehaviorTree ID="Main">
        <Parallel success_count="1" failure_count="2">
            <Sequence>
                <Condition ID="Isa" />
                <Action ID="SetX" />
            </Sequence>
            <Sequence>
                <Condition ID="Isb" />
                <Action ID="SetY" />
            </Sequence>
        </Parallel>
    </BehaviorTree>
    <TreeNodesModel>
        <SubTree ID="Main" conditions="a b x y" goal="y" />
        <Action ID="SetX" pre="" post="x" />
        <Action ID="SetY" pre="" post="y" />
        <Condition ID="Isa" literal="a" />
        <Condition ID="Isb" literal="b" />
    </TreeNodesModel>
</root>
