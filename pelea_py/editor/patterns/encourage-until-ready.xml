<?xml version="1.0" encoding="UTF-8"?>
<!-- A pattern (the editor's "Insert pattern…"): inserted at the chosen state, "@here" is that state. -->
<pattern name="encourage-until-ready" title="Encourage until ready: a while-loop">
  <description>The robot invites the person, then encourages them until its sensors say they are ready
    (a while-loop on a sensed fact); then the activity begins.</description>
  <types><type name="robot"/><type name="person"/></types>
  <predicates>
    <predicate name="invited" kind="internal">
      <param name="r" type="robot"/><param name="who" type="person"/>
    </predicate>
    <predicate name="ready" kind="sensed"><param name="who" type="person"/></predicate>
    <predicate name="activity-begun" kind="internal"><param name="who" type="person"/></predicate>
  </predicates>
  <workflow>
    <state id="@here"><fact predicate="activity-begun" args="?p" negated="true"/></state>
    <action name="invite-person" from="@here" to="waiting-for-ready">
      <add predicate="invited" args="?r ?p"/>
    </action>
    <state id="waiting-for-ready"><fact predicate="invited" args="?r ?p"/></state>
    <action name="encourage" from="waiting-for-ready" to="waiting-for-ready">
      <add predicate="ready" args="?p"/>
    </action>
    <action name="begin-activity" from="waiting-for-ready" to="activity-ready">
      <add predicate="activity-begun" args="?p"/>
    </action>
    <state id="activity-ready"><fact predicate="activity-begun" args="?p"/></state>
    <while-loop state="waiting-for-ready" until="ready" until-args="?p" exit="begin-activity"/>
  </workflow>
  <catalogue>
    <action name="invite-person"><command name="say" args="{p}, shall we play together?"/></action>
    <action name="encourage"><command name="say" args="Come on, {p}, you can do it!"/></action>
    <action name="begin-activity"><command name="say" args="Great, let's begin!"/></action>
  </catalogue>
</pattern>
