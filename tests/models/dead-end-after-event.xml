<?xml version="1.0" encoding="UTF-8"?>
<!-- A dead end only an event shows: the lights going off also sends the audience away, and nothing
     brings it back, so the closing bow can never be made. The compiler's recovery checks look at
     the island's restoration point, which does not need the audience; pelea check plays the event. -->
<use-case name="show" format="1">
  <types>
    <type name="robot"/>
  </types>
  <predicates>
    <predicate name="audience-present" kind="sensed"/>
    <predicate name="dark" kind="sensed"/>
    <predicate name="ball-here" kind="sensed"/>
    <predicate name="juggled" kind="internal"><param name="r" type="robot"/></predicate>
    <predicate name="bowed" kind="internal" persistent="true"><param name="r" type="robot"/></predicate>
    <predicate name="show-over" kind="internal"/>
    <predicate name="show-on" kind="internal"/>
  </predicates>
  <workflow start="waiting">
    <state id="waiting"/>
    <action name="start-show" from="waiting" to="juggling"><add predicate="show-on"/></action>
    <island name="act" restoration-point="juggling">
      <state id="juggling"><fact predicate="ball-here"/><fact predicate="show-on"/></state>
      <action name="juggle" from="juggling" to="juggled"><add predicate="juggled" args="?r"/></action>
      <state id="juggled"><fact predicate="juggled" args="?r"/></state>
      <action name="end-show" from="juggled" to="closing"><add predicate="show-over"/></action>
    </island>
    <state id="closing"><fact predicate="show-over"/><fact predicate="audience-present"/></state>
    <action name="bow" from="closing" to="closing"><add predicate="bowed" args="?r"/></action>
  </workflow>
  <events>
    <event name="lights-off">
      <unexpected><add predicate="dark"/><delete predicate="audience-present"/></unexpected>
      <corrective-action name="turn-on-lights">
        <fact predicate="dark"/>
        <delete predicate="dark"/>
      </corrective-action>
    </event>
  </events>
  <problems>
    <problem name="evening">
      <objects><object name="robbie" type="robot"/></objects>
      <init><fact predicate="audience-present"/><fact predicate="ball-here"/></init>
      <goal><fact predicate="bowed" args="robbie"/></goal>
    </problem>
  </problems>
</use-case>
