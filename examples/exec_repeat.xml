<root BTCPP_format="4" main_tree_to_execute="Main">
    <BehaviorTree ID="Main">
        <Repeat num_cycles="2">
            <Fallback>
                <Sequence>
                    <Condition ID="Nota" />
                    <Action ID="SetA" />
                </Sequence>
                <Sequence>
                    <Condition ID="Notb" />
                    <Action ID="SetB" />
                </Sequence>
            </Fallback>
        </Repeat>
    </BehaviorTree>
    <TreeNodesModel>
        <SubTree ID="Main" conditions="a b" />
        <Action ID="SetA" pre="" post="a" />
        <Action ID="SetB" pre="" post="b" />
        <Condition ID="Nota" literal="!a" />
        <Condition ID="Notb" literal="!b" />
    </TreeNodesModel>
</root>
