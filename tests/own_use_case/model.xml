<?xml version="1.0" encoding="UTF-8"?>
<!-- A use case written outside the project, as a care professional would: a memory game with an
     elderly resident. The robot notices and welcomes her (island 1), then plays rounds of cards
     (island 2, a for-loop). If she is tired, the robot offers a break and the phase starts again.
     Two problems: a short morning game and a longer afternoon one. Its catalogues are beside it. -->
<use-case name="memory-game" format="1">
  <types>
    <type name="robot"/>
    <type name="resident"/>
  </types>
  <predicates>
    <predicate name="resident-present" kind="sensed">
      <param name="robot" type="robot"/><param name="resident" type="resident"/>
    </predicate>
    <predicate name="welcomed" kind="internal">
      <param name="robot" type="robot"/><param name="resident" type="resident"/>
    </predicate>
    <predicate name="game-started" kind="internal">
      <param name="robot" type="robot"/><param name="resident" type="resident"/>
    </predicate>
    <predicate name="cards-shown" kind="internal">
      <param name="robot" type="robot"/><param name="resident" type="resident"/>
    </predicate>
    <predicate name="game-over" kind="internal">
      <param name="robot" type="robot"/><param name="resident" type="resident"/>
    </predicate>
    <predicate name="resident-tired" kind="sensed">
      <param name="resident" type="resident"/>
    </predicate>
  </predicates>
  <functions>
    <function name="rounds-played" kind="internal"/>
    <function name="rounds" kind="static"/>
  </functions>
  <workflow start="waiting">
    <state id="waiting"/>
    <action name="notice-resident" from="waiting" to="present">
      <add predicate="resident-present" args="?r ?res"/>
    </action>
    <island name="welcome" restoration-point="present">
      <state id="present"><fact predicate="resident-present" args="?r ?res"/></state>
      <action name="welcome-resident" from="present" to="welcomed">
        <add predicate="welcomed" args="?r ?res"/>
      </action>
      <state id="welcomed">
        <fact predicate="resident-present" args="?r ?res"/>
        <fact predicate="welcomed" args="?r ?res"/>
      </state>
      <action name="start-game" from="welcomed" to="game-ready">
        <add predicate="game-started" args="?r ?res"/>
      </action>
    </island>
    <island name="cards" restoration-point="game-ready">
      <state id="game-ready"><fact predicate="game-started" args="?r ?res"/></state>
      <action name="show-cards" from="game-ready" to="cards-shown">
        <add predicate="cards-shown" args="?r ?res"/>
      </action>
      <state id="cards-shown"><fact predicate="cards-shown" args="?r ?res"/></state>
      <action name="praise-answer" from="cards-shown" to="game-ready">
        <delete predicate="cards-shown" args="?r ?res"/>
      </action>
      <action name="end-game" from="game-ready" to="done">
        <add predicate="game-over" args="?r ?res"/>
      </action>
      <state id="done"><fact predicate="game-over" args="?r ?res"/></state>
    </island>
    <for-loop state="game-ready" counter="rounds-played" bound="rounds" last="praise-answer" exit="end-game"/>
  </workflow>
  <events>
    <event name="resident-tired">
      <param name="res" type="resident"/>
      <unexpected><add predicate="resident-tired" args="?res"/></unexpected>
      <corrective-action name="offer-break">
        <fact predicate="resident-tired" args="?res"/>
        <fact predicate="resident-present" args="?r ?res"/>
        <delete predicate="resident-tired" args="?res"/>
      </corrective-action>
    </event>
  </events>
  <problems>
    <problem name="morning">
      <objects><object name="pepper" type="robot"/><object name="maria" type="resident"/></objects>
      <init><value function="rounds" value="2"/></init>
      <goal><fact predicate="game-over" args="pepper maria"/></goal>
    </problem>
    <problem name="afternoon">
      <objects><object name="pepper" type="robot"/><object name="maria" type="resident"/></objects>
      <init><value function="rounds" value="3"/></init>
      <goal><fact predicate="game-over" args="pepper maria"/></goal>
    </problem>
  </problems>
</use-case>
