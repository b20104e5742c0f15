<root BTCPP_format="4" main_tree_to_execute="Main">
    <BehaviorTree ID="Main">
        <Fallback name="enter the room">
            <Condition ID="IsInside" />
            <Sequence>
                <Fallback name="get the door open">
                    <Condition ID="IsDoorOpen" />
                    <Sequence>
                        <Fallback>
                            <Condition ID="NotDoorLocked" />
                            <Action ID="Unlock" />
                        </Fallback>
                        <Action ID="OpenDoor" />
                    </Sequence>
                </Fallback>
                <Action ID="WalkIn" />
            </Sequence>
        </Fallback>
    </BehaviorTree>
    <TreeNodesModel>
        <SubTree ID="Main" conditions="DoorOpen DoorLocked HasKey Inside" assume="!DoorOpen | !DoorLocked; !DoorLocked | !Inside" />
        <Action ID="Unlock" pre="DoorLocked HasKey" post="!DoorLocked" />
        <Action ID="OpenDoor" pre="!DoorOpen !DoorLocked" post="DoorOpen" />
        <Action ID="WalkIn" pre="DoorOpen !Inside" post="Inside" />
        <Condition ID="IsDoorOpen" literal="DoorOpen" />
        <Condition ID="NotDoorLocked" literal="!DoorLocked" />
        <Condition ID="IsInside" literal="Inside" />
    </TreeNodesModel>
</root>
