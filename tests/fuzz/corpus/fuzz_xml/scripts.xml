<root BTCPP_format="4" main_tree_to_execute="Main">
  <BehaviorTree ID="Main">
    <Sequence>
      <ScriptCondition code="battery_ok &amp;&amp; !stuck"/>
      <Script code="door_open := true; armed = false"/>
      <Fallback>
        <Action ID="Open" _skipIf="door_open" _onSuccess="opened := true"/>
        <Action ID="Push"/>
      </Fallback>
      <Precondition if="door_open == true" else="FAILURE">
        <Action ID="Enter" _failureIf="armed" _post="entered := true"/>
      </Precondition>
    </Sequence>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="Open" pre="!door_open" post="door_open"/>
    <Action ID="Push" pre="" post="pushed"/>
    <Action ID="Enter" pre="door_open" post="inside"/>
  </TreeNodesModel>
</root>
