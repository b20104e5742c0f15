<root BTCPP_format="4" main_tree_to_execute="Main">
    <BehaviorTree ID="Main">
        <Fallback name="finish">
            <Sequence name="hopeless">
                <Action ID="Drop" />
                <Action ID="NeedX" />
            </Sequence>
            <Action ID="Other" name="the other way" />
        </Fallback>
    </BehaviorTree>
    <TreeNodesModel>
        <SubTree ID="Main" conditions="x y done" goal="done" />
        <Action ID="Drop" pre="" post="!x" />
        <Action ID="NeedX" pre="x" post="done" />
        <Action ID="Other" pre="y" post="done" />
    </TreeNodesModel>
</root>
