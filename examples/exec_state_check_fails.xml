<root BTCPP_format="4" main_tree_to_execute="Main">
    <BehaviorTree ID="Main">
        <Sequence name="Use it">
            <Fallback name="Get it near">
                <Condition ID="IsObjectNear" name="Is it near?" />
                <Action ID="PassObject" />
            </Fallback>
            <Action ID="UseObject" />
        </Sequence>
    </BehaviorTree>
    <TreeNodesModel>
        <SubTree ID="Main" conditions="ObjectNear ObjectFunctioning" />
        <Action ID="PassObject" pre="!ObjectNear" post="ObjectNear" />
        <Action ID="UseObject" pre="ObjectNear ObjectFunctioning" post="" />
        <Condition ID="IsObjectNear" literal="ObjectNear" />
    </TreeNodesModel>
</root>
