<?xml version="1.0" encoding="UTF-8"?>
<!-- A pattern (the editor's "Insert pattern…"): inserted at the chosen state, "@here" is that state. -->
<pattern name="group-turn" title="A group turn">
  <description>Members of a group take turns in seat order: whose turn it is plays, then passes the turn
    to the next one (next-in-turn, given in each problem), until the turns end. Who starts is the
    planner's choice. The turn is persistent: after an event it is still the same member's turn.</description>
  <types><type name="robot"/><type name="member"/></types>
  <predicates>
    <predicate name="turn-of" kind="internal" persistent="true"><param name="m" type="member"/></predicate>
    <predicate name="played-turn" kind="internal"><param name="m" type="member"/></predicate>
    <predicate name="in-turns" kind="internal"/>
    <predicate name="turns-over" kind="internal"/>
    <predicate name="next-in-turn" kind="static">
      <param name="m" type="member"/><param name="next" type="member"/>
    </predicate>
  </predicates>
  <workflow>
    <state id="@here"><fact predicate="turns-over" negated="true"/></state>
    <action name="start-turns" from="@here" to="turn-of-member">
      <add predicate="in-turns"/><add predicate="turn-of" args="?m"/>
    </action>
    <state id="turn-of-member"><fact predicate="in-turns"/><fact predicate="turn-of" args="?m"/></state>
    <action name="take-turn" from="turn-of-member" to="turn-taken">
      <add predicate="played-turn" args="?m"/>
    </action>
    <state id="turn-taken">
      <fact predicate="played-turn" args="?m"/><fact predicate="next-in-turn" args="?m ?n"/>
    </state>
    <action name="pass-turn" from="turn-taken" to="turn-of-member">
      <delete predicate="played-turn" args="?m"/>
      <delete predicate="turn-of" args="?m"/>
      <add predicate="turn-of" args="?n"/>
    </action>
    <action name="end-turns" from="turn-of-member" to="turns-ended">
      <delete predicate="in-turns"/><add predicate="turns-over"/>
    </action>
    <state id="turns-ended"><fact predicate="turns-over"/></state>
  </workflow>
  <catalogue>
    <action name="start-turns"><command name="say" args="Let's take turns!"/></action>
    <action name="take-turn"><command name="say" args="Your turn, {m}!"/></action>
    <action name="pass-turn"><command name="say" args="Thank you, {m}. Now it is {n}'s turn."/></action>
  </catalogue>
</pattern>
