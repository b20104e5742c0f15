<root BTCPP_format="4"><BehaviorTree ID="Main">
<Sequence name="a&#xE9;b"><AlwaysSuccess/></Sequence></BehaviorTree><!-- &#xD800; --></root>