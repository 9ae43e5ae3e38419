<?xml version="1.0" encoding="UTF-8"?>
<!-- IPC blocksworld (4 operators), the paper's Figure 11 island 1 without the player change.
     Untyped STRIPS with the IPC names, so the IPC problem files run against the generated domain. -->
<use-case name="blocks" format="1">
  <description>Classical 4-operator blocksworld: one hand stacks blocks into a goal tower.</description>
  <predicates>
    <predicate name="on" kind="sensed"><param name="x"/><param name="y"/></predicate>
    <predicate name="ontable" kind="sensed"><param name="x"/></predicate>
    <predicate name="clear" kind="sensed"><param name="x"/></predicate>
    <predicate name="handempty" kind="sensed"/>
    <predicate name="holding" kind="sensed"><param name="x"/></predicate>
  </predicates>
  <workflow>
    <state id="free-block-on-table">
      <fact predicate="clear" args="?x"/>
      <fact predicate="ontable" args="?x"/>
      <fact predicate="handempty"/>
    </state>
    <action name="pick-up" from="free-block-on-table" to="holding-block">
      <delete predicate="ontable" args="?x"/>
      <delete predicate="clear" args="?x"/>
      <delete predicate="handempty"/>
      <add predicate="holding" args="?x"/>
    </action>
    <state id="holding-block">
      <fact predicate="holding" args="?x"/>
    </state>
    <action name="put-down" from="holding-block" to="free-block-on-table">
      <delete predicate="holding" args="?x"/>
      <add predicate="clear" args="?x"/>
      <add predicate="handempty"/>
      <add predicate="ontable" args="?x"/>
    </action>
    <state id="holding-above-free-block">
      <fact predicate="holding" args="?x"/>
      <fact predicate="clear" args="?y"/>
    </state>
    <action name="stack" from="holding-above-free-block" to="free-block-on-block">
      <delete predicate="holding" args="?x"/>
      <delete predicate="clear" args="?y"/>
      <add predicate="clear" args="?x"/>
      <add predicate="handempty"/>
      <add predicate="on" args="?x ?y"/>
    </action>
    <state id="free-block-on-block">
      <fact predicate="on" args="?x ?y"/>
      <fact predicate="clear" args="?x"/>
      <fact predicate="handempty"/>
    </state>
    <action name="unstack" from="free-block-on-block" to="holding-block">
      <add predicate="holding" args="?x"/>
      <add predicate="clear" args="?y"/>
      <delete predicate="clear" args="?x"/>
      <delete predicate="handempty"/>
      <delete predicate="on" args="?x ?y"/>
    </action>
  </workflow>
  <problems>
    <!-- IPC probBLOCKS-4-0 -->
    <problem name="blocks-4-0">
      <objects>
        <object name="d"/><object name="b"/><object name="a"/><object name="c"/>
      </objects>
      <init>
        <fact predicate="clear" args="c"/><fact predicate="clear" args="a"/>
        <fact predicate="clear" args="b"/><fact predicate="clear" args="d"/>
        <fact predicate="ontable" args="c"/><fact predicate="ontable" args="a"/>
        <fact predicate="ontable" args="b"/><fact predicate="ontable" args="d"/>
        <fact predicate="handempty"/>
      </init>
      <goal>
        <fact predicate="on" args="d c"/><fact predicate="on" args="c b"/><fact predicate="on" args="b a"/>
      </goal>
    </problem>
  </problems>
</use-case>
