<root BTCPP_format="4" main_tree_to_execute="Main">
    <BehaviorTree ID="Main">
        <Sequence>
            <IfThenElse name="door open?">
                <Condition ID="IsOpen" />
                <Action ID="Walk" />
                <Sequence>
                    <Action ID="OpenDoor" />
                    <Action ID="Crawl" />
                </Sequence>
            </IfThenElse>
            <AlwaysSuccess name="report" />
        </Sequence>
    </BehaviorTree>
    <TreeNodesModel>
        <SubTree ID="Main" conditions="Open Lit Locked Inside" goal="Inside" />
        <Action ID="Walk" pre="Open Lit" post="Inside" />
        <Action ID="OpenDoor" pre="!Locked" post="Open" />
        <Action ID="Crawl" pre="Open" post="Inside" />
        <Condition ID="IsOpen" literal="Open" />
    </TreeNodesModel>
</root>
