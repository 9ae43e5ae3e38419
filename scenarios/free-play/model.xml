<?xml version="1.0" encoding="UTF-8"?>
<!-- Free play with two children: a non-guided session. The robot opens the play, then, for a number
     of rounds, invites one child whose choice is open to an activity and leads it; which child and
     which activity is the planner's choice (docs/model-format.md shows how to make it the child's).
     After the rounds it closes the play and says goodbye to each child. If a child gets upset, the
     robot comforts them; in the play island every invitation starts again, in the closing phase
     the goodbyes go on where they stopped. The robot leads one activity at a time: inviting a child
     makes it busy until the activity is done, so no second invitation comes between. -->
<use-case name="free-play" format="1">
  <description>Free-play music session for two children, led by a social robot.</description>
  <types>
    <type name="robot"/>
    <type name="child"/>
    <type name="activity"/>
  </types>
  <predicates>
    <predicate name="child-present" kind="sensed"><param name="child" type="child"/></predicate>
    <predicate name="child-upset" kind="sensed"><param name="child" type="child"/></predicate>
    <predicate name="play-time" kind="internal"/>
    <predicate name="choice-open" kind="internal"><param name="child" type="child"/></predicate>
    <predicate name="robot-free" kind="internal"><param name="robot" type="robot"/></predicate>
    <predicate name="invited" kind="internal">
      <param name="robot" type="robot"/><param name="child" type="child"/><param name="activity" type="activity"/>
    </predicate>
    <predicate name="activity-done" kind="internal">
      <param name="child" type="child"/><param name="activity" type="activity"/>
    </predicate>
    <predicate name="play-closed" kind="internal"/>
    <predicate name="said-goodbye" kind="internal" persistent="true">
      <param name="robot" type="robot"/><param name="child" type="child"/>
    </predicate>
  </predicates>
  <functions>
    <function name="rounds-played" kind="internal"/>
    <function name="rounds" kind="static"/>
  </functions>

  <workflow start="waiting">
    <state id="waiting"/>
    <action name="open-play" from="waiting" to="free-play">
      <add predicate="play-time"/>
      <add predicate="robot-free" args="?r"/>
    </action>

    <island name="play" restoration-point="free-play">
      <enabling predicate="play-time">
        <state id="free-play">
          <fact predicate="child-present" args="?c"/>
          <fact predicate="choice-open" args="?c"/>
          <fact predicate="robot-free" args="?r"/>
        </state>
        <action name="invite-child" from="free-play" to="invited">
          <delete predicate="choice-open" args="?c"/>
          <delete predicate="robot-free" args="?r"/>
          <add predicate="invited" args="?r ?c ?a"/>
        </action>
        <state id="invited">
          <fact predicate="child-present" args="?c"/>
          <fact predicate="invited" args="?r ?c ?a"/>
        </state>
        <action name="lead-activity" from="invited" to="free-play">
          <delete predicate="invited" args="?r ?c ?a"/>
          <add predicate="activity-done" args="?c ?a"/>
          <add predicate="choice-open" args="?c"/>
          <add predicate="robot-free" args="?r"/>
        </action>
      </enabling>
      <action name="end-play" from="free-play" to="closing">
        <delete predicate="play-time"/>
        <add predicate="play-closed"/>
      </action>
    </island>
    <for-loop state="free-play" counter="rounds-played" bound="rounds" last="lead-activity" exit="end-play"/>

    <!-- The closing phase, outside every island: an event here is handled where it happens. -->
    <state id="closing">
      <fact predicate="play-closed"/>
      <fact predicate="child-present" args="?c"/>
    </state>
    <action name="say-goodbye" from="closing" to="closing">
      <add predicate="said-goodbye" args="?r ?c"/>
    </action>
  </workflow>

  <events>
    <event name="child-upset">
      <param name="c" type="child"/>
      <unexpected><add predicate="child-upset" args="?c"/></unexpected>
      <corrective-action name="comfort-child" x="300" y="400">
        <fact predicate="child-upset" args="?c"/>
        <fact predicate="child-present" args="?c"/>
        <delete predicate="child-upset" args="?c"/>
      </corrective-action>
    </event>
  </events>

  <problems>
    <problem name="two-children">
      <objects>
        <object name="nao" type="robot"/>
        <object name="ana" type="child"/>
        <object name="ben" type="child"/>
        <object name="dance" type="activity"/>
        <object name="drums" type="activity"/>
      </objects>
      <init>
        <fact predicate="child-present" args="ana"/>
        <fact predicate="child-present" args="ben"/>
        <fact predicate="choice-open" args="ana"/>
        <fact predicate="choice-open" args="ben"/>
        <value function="rounds" value="2"/>
      </init>
      <goal>
        <fact predicate="activity-done" args="ana dance"/>
        <fact predicate="activity-done" args="ben drums"/>
        <fact predicate="said-goodbye" args="nao ana"/>
        <fact predicate="said-goodbye" args="nao ben"/>
      </goal>
    </problem>
  </problems>
</use-case>
