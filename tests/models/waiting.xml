<?xml version="1.0" encoding="UTF-8"?>
<!-- A while-loop over a sensed fact, an island whose actions add only sensed facts, and a negated fact. -->
<use-case name="waiting" format="1">
  <types><type name="child"/></types>
  <predicates>
    <predicate name="child-ready" kind="sensed"><param name="c" type="child"/></predicate>
    <predicate name="encouraged" kind="sensed"><param name="c" type="child"/></predicate>
    <predicate name="playing" kind="sensed"><param name="c" type="child"/></predicate>
    <predicate name="distracted" kind="sensed"><param name="c" type="child"/></predicate>
  </predicates>
  <workflow start="waiting-for-child">
    <island name="warm-up" restoration-point="waiting-for-child">
      <state id="waiting-for-child">
        <fact predicate="distracted" args="?c" negated="true"/>
      </state>
      <action name="encourage" from="waiting-for-child" to="waiting-for-child">
        <add predicate="encouraged" args="?c"/>
      </action>
      <action name="start-game" from="waiting-for-child" to="game">
        <add predicate="playing" args="?c"/>
      </action>
      <state id="game"><fact predicate="playing" args="?c"/></state>
    </island>
    <while-loop state="waiting-for-child" until="child-ready" until-args="?c" exit="start-game"/>
  </workflow>
  <events>
    <event name="child-distracted">
      <param name="c" type="child"/>
      <unexpected><add predicate="distracted" args="?c"/></unexpected>
      <corrective-action name="call-child"><delete predicate="distracted" args="?c"/></corrective-action>
    </event>
  </events>
  <problems>
    <problem name="ready">
      <objects><object name="ana" type="child"/></objects>
      <init><fact predicate="child-ready" args="ana"/></init>
      <goal><fact predicate="playing" args="ana"/></goal>
    </problem>
  </problems>
</use-case>
