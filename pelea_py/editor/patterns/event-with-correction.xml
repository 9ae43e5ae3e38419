<?xml version="1.0" encoding="UTF-8"?>
<!-- A pattern (the editor's "Insert pattern…"): an event with its corrective action, at no state. -->
<pattern name="event-with-correction" title="An event with its corrective action">
  <description>The person walks away (sensed); the robot calls them back, then the session goes back to
    the restoration point of the island it was in. A model with events needs an island: insert a
    greeting phase first if yours has none.</description>
  <types><type name="robot"/><type name="person"/></types>
  <predicates>
    <predicate name="person-away" kind="sensed"><param name="who" type="person"/></predicate>
  </predicates>
  <events>
    <event name="person-walks-away">
      <param name="p" type="person"/>
      <unexpected><add predicate="person-away" args="?p"/></unexpected>
      <corrective-action name="call-person-back">
        <fact predicate="person-away" args="?p"/>
        <delete predicate="person-away" args="?p"/>
      </corrective-action>
    </event>
  </events>
  <catalogue>
    <action name="call-person-back"><command name="say" args="{p}, please come back!"/></action>
  </catalogue>
</pattern>
