<?xml version="1.0" encoding="UTF-8"?>
<!-- A pattern (the editor's "Insert pattern…"): inserted at the chosen state, "@here" is that state. -->
<pattern name="rounds" title="Rounds: a for-loop">
  <description>A number of rounds, each played then ended; a for-loop counts them and leaves after the
    last one. How many rounds each problem says (rounds, 3 to begin with).</description>
  <types><type name="robot"/></types>
  <predicates>
    <predicate name="in-rounds" kind="internal"><param name="r" type="robot"/></predicate>
    <predicate name="round-played" kind="internal"><param name="r" type="robot"/></predicate>
    <predicate name="rounds-done" kind="internal"><param name="r" type="robot"/></predicate>
  </predicates>
  <functions>
    <function name="round-counter" kind="internal"/>
    <function name="rounds" kind="static"/>
  </functions>
  <workflow>
    <state id="@here"><fact predicate="rounds-done" args="?r" negated="true"/></state>
    <action name="start-rounds" from="@here" to="round-ready">
      <add predicate="in-rounds" args="?r"/>
    </action>
    <state id="round-ready"><fact predicate="in-rounds" args="?r"/></state>
    <action name="play-round" from="round-ready" to="round-over">
      <add predicate="round-played" args="?r"/>
    </action>
    <state id="round-over"><fact predicate="round-played" args="?r"/></state>
    <action name="end-round" from="round-over" to="round-ready">
      <delete predicate="round-played" args="?r"/>
    </action>
    <action name="finish-rounds" from="round-ready" to="rounds-finished">
      <delete predicate="in-rounds" args="?r"/>
      <add predicate="rounds-done" args="?r"/>
    </action>
    <state id="rounds-finished"><fact predicate="rounds-done" args="?r"/></state>
    <for-loop state="round-ready" counter="round-counter" bound="rounds" last="end-round" exit="finish-rounds"/>
  </workflow>
  <problem-values>
    <value function="rounds" value="3"/>
  </problem-values>
  <catalogue>
    <action name="start-rounds"><command name="say" args="Let's play!"/></action>
    <action name="play-round"><command name="say" args="Here is a new round."/></action>
    <action name="end-round"><command name="say" args="Well played!"/></action>
    <action name="finish-rounds"><command name="say" args="That was the last round."/></action>
  </catalogue>
</pattern>
