<root BTCPP_format="4" main_tree_to_execute="Main">
    <BehaviorTree ID="Main">
        <Sequence>
            <Fallback>
                <Condition ID="IsHolding" />
                <Sequence>
                    <Fallback>
                        <Condition ID="IsAtObject" />
                        <Action ID="MoveToObject" />
                    </Fallback>
                    <Parallel success_count="2" failure_count="1">
                        <Action ID="LightsOn" />
                        <Action ID="Beep" />
                    </Parallel>
                    <Action ID="Grasp" />
                </Sequence>
            </Fallback>
            <Fallback>
                <Condition ID="IsAtTable" />
                <Action ID="MoveToTable" />
            </Fallback>
            <Action ID="Place" />
        </Sequence>
    </BehaviorTree>
    <TreeNodesModel>
        <SubTree ID="Main" goal="Placed HandEmpty" />
        <Action ID="MoveToObject" pre="!AtObject" post="AtObject !AtTable" />
        <Action ID="Grasp" pre="AtObject HandEmpty ObjectVisible" post="Holding !HandEmpty" />
        <Action ID="MoveToTable" pre="!AtTable" post="AtTable !AtObject" />
        <Action ID="Place" pre="AtTable Holding" post="!Holding HandEmpty Placed" />
        <Action ID="LightsOn" pre="" post="ObjectVisible" />
        <Action ID="Beep" pre="" post="Beeped" />
        <Condition ID="IsAtObject" literal="AtObject" />
        <Condition ID="IsAtTable" literal="AtTable" />
        <Condition ID="IsHolding" literal="Holding" />
    </TreeNodesModel>
</root>
