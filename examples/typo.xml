<root BTCPP_format="4" main_tree_to_execute="Main">
    <BehaviorTree ID="Main">
        <Sequence>
            <Fallback>
                <Condition ID="IsObjectNear" />
                <Action ID="PassObject" />
            </Fallback>
            <Action ID="UseObject" />
        </Sequence>
    </BehaviorTree>
    <TreeNodesModel>
        <SubTree ID="Main" conditions="ObjectNear ObjectFunctioning" />
        <Action ID="PassObject" pre="!ObjectNeer" post="ObjectNear" />
        <Action ID="UseObject" pre="ObjectFunctioning ObjectNear" post="" />
        <Condition ID="IsObjectNear" literal="ObjectNear" />
    </TreeNodesModel>
</root>
