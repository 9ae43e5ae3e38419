<?xml version="1.0" encoding="UTF-8"?>
<!-- A pattern (the editor's "Insert pattern…"): inserted at the chosen state, "@here" is that state. -->
<pattern name="greeting-phase" title="A greeting phase with its restoration point">
  <description>The robot finds the person, then greets them, in an island: after an event the session
    goes back to its restoration point and the person is greeted again.</description>
  <types><type name="robot"/><type name="person"/></types>
  <predicates>
    <predicate name="person-found" kind="sensed">
      <param name="r" type="robot"/><param name="who" type="person"/>
    </predicate>
    <predicate name="greeted" kind="internal">
      <param name="r" type="robot"/><param name="who" type="person"/>
    </predicate>
  </predicates>
  <workflow>
    <state id="@here"><fact predicate="greeted" args="?r ?p" negated="true"/></state>
    <action name="find-person" from="@here" to="person-ready">
      <add predicate="person-found" args="?r ?p"/>
    </action>
    <island name="greeting" restoration-point="person-ready">
      <state id="person-ready"><fact predicate="person-found" args="?r ?p"/></state>
      <action name="greet-person" from="person-ready" to="person-greeted">
        <add predicate="greeted" args="?r ?p"/>
      </action>
      <state id="person-greeted"><fact predicate="greeted" args="?r ?p"/></state>
    </island>
  </workflow>
  <catalogue>
    <action name="find-person"><command name="say" args="Hello! Where are you, {p}?"/></action>
    <action name="greet-person"><command name="say" args="Hello, {p}! Nice to see you."/></action>
  </catalogue>
</pattern>
