<root BTCPP_format="4" main_tree_to_execute="Main">
    <BehaviorTree ID="Main">
        <Fallback>
            <Inverter>
                <Sequence>
                    <Condition ID="Isa" />
                    <Condition ID="Isb" />
                </Sequence>
            </Inverter>
            <ForceFailure>
                <Action ID="SetC" />
            </ForceFailure>
            <Condition ID="Isc" />
        </Fallback>
    </BehaviorTree>
    <TreeNodesModel>
        <SubTree ID="Main" conditions="a b c" goal="!c" />
        <Action ID="SetC" pre="" post="c" />
        <Condition ID="Isa" literal="a" />
        <Condition ID="Isb" literal="b" />
        <Condition ID="Isc" literal="c" />
    </TreeNodesModel>
</root>
