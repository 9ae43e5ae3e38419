<?xml version="1.0" encoding="UTF-8"?>
<!-- The restoration point needs a persistent fact that an island action deletes and none adds back:
     the restorer leaves persistent facts as they are, so the island could never start again. -->
<use-case name="mini" format="1">
  <types>
    <type name="robot"/>
    <type name="person"/>
  </types>
  <predicates>
    <predicate name="seen" kind="sensed"><param name="r" type="robot"/><param name="p" type="person"/></predicate>
    <predicate name="greeted" kind="internal"><param name="r" type="robot"/><param name="p" type="person"/></predicate>
    <predicate name="done" kind="internal"><param name="p" type="person"/></predicate>
    <predicate name="welcome" kind="internal" persistent="true"><param name="p" type="person"/></predicate>
    <predicate name="gone" kind="sensed"><param name="p" type="person"/></predicate>
  </predicates>
  <functions>
    <function name="waves" kind="internal"/>
    <function name="wave-goal" kind="static"><param name="p" type="person"/></function>
  </functions>
  <workflow start="idle">
    <state id="idle"/>
    <action name="look" from="idle" to="seen-person"><add predicate="seen" args="?r ?p"/><add predicate="welcome" args="?p"/></action>
    <island name="meeting" restoration-point="seen-person">
      <state id="seen-person"><fact predicate="seen" args="?r ?p"/><fact predicate="welcome" args="?p"/></state>
      <action name="wave" from="seen-person" to="seen-person"><add predicate="greeted" args="?r ?p"/></action>
      <action name="finish" from="seen-person" to="end">
        <add predicate="done" args="?p"/>
        <delete predicate="welcome" args="?p"/>
      </action>
      <state id="end"><fact predicate="done" args="?p"/></state>
    </island>
    <for-loop state="seen-person" counter="waves" bound="wave-goal" bound-args="?p" last="wave" exit="finish"/>
  </workflow>
  <events>
    <event name="person-left">
      <param name="p" type="person"/>
      <unexpected><add predicate="gone" args="?p"/><delete predicate="seen" args="?r ?p"/></unexpected>
      <corrective-action name="call-back">
        <delete predicate="gone" args="?p"/><add predicate="seen" args="?r ?p"/>
      </corrective-action>
    </event>
  </events>
  <problems>
    <problem name="one">
      <objects><object name="robbie" type="robot"/><object name="ann" type="person"/></objects>
      <init><value function="wave-goal" args="ann" value="2"/></init>
      <goal><fact predicate="done" args="ann"/></goal>
    </problem>
  </problems>
</use-case>
