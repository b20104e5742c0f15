<root BTCPP_format="4" main_tree_to_execute="Main">
    <BehaviorTree ID="Main">
        <Fallback>
            <Sequence>
                <Action ID="A" />
                <Action ID="B" />
            </Sequence>
            <Action ID="C" />
        </Fallback>
    </BehaviorTree>
    <TreeNodesModel>
        <SubTree ID="Main" conditions="p q r" />
        <Action ID="A" pre="p" post="!r" />
        <Action ID="B" pre="q" post="" />
        <Action ID="C" pre="r" post="" />
    </TreeNodesModel>
</root>
