<?xml version="1.0" encoding="UTF-8"?>
<!-- The social blocks game of the paper's Figures 11-13: a child and the robot take turns to
     move misplaced blocks into a tower. Which block moves first is not known beforehand, so the
     game is a disconnected graph enabled by (play-time); finish-exercise ends it (Figure 12).
     Every block predicate is sensed (Figure 13): a block that falls is handled by replanning
     from the sensed state, not by a restorer. -->
<use-case name="blocks-game" format="1">
  <description>Turn-based collaborative blocks game between a child and the robot.</description>
  <types>
    <type name="block"/>
    <type name="player"/>
  </types>
  <predicates>
    <predicate name="on" kind="sensed">
      <param name="obj" type="block"/><param name="underObj" type="block"/>
    </predicate>
    <predicate name="on-table" kind="sensed"><param name="obj" type="block"/></predicate>
    <predicate name="clear" kind="sensed"><param name="obj" type="block"/></predicate>
    <predicate name="arm-empty" kind="sensed"><param name="pl" type="player"/></predicate>
    <predicate name="holding-by" kind="sensed">
      <param name="obj" type="block"/><param name="pl" type="player"/>
    </predicate>
    <predicate name="play-time" kind="internal"/>
    <predicate name="turn" kind="internal" persistent="true"><param name="pl" type="player"/></predicate>
    <predicate name="moved" kind="internal"><param name="pl" type="player"/></predicate>
    <predicate name="next-player" kind="static">
      <param name="pl" type="player"/><param name="other" type="player"/>
    </predicate>
    <predicate name="exercise-finished" kind="internal"/>
  </predicates>
  <workflow>
    <state id="welcome">
      <fact predicate="exercise-finished" negated="true"/>
    </state>
    <action name="start-game" from="welcome">
      <add predicate="play-time"/>
    </action>

    <enabling predicate="play-time">
      <state id="free-block-on-table">
        <fact predicate="clear" args="?b"/><fact predicate="on-table" args="?b"/>
        <fact predicate="arm-empty" args="?pl"/><fact predicate="turn" args="?pl"/>
      </state>
      <action name="pick-up" from="free-block-on-table" to="holding-block">
        <add predicate="holding-by" args="?b ?pl"/>
        <delete predicate="on-table" args="?b"/>
        <delete predicate="clear" args="?b"/>
        <delete predicate="arm-empty" args="?pl"/>
      </action>
      <state id="free-block-on-block">
        <fact predicate="on" args="?b ?u"/><fact predicate="clear" args="?b"/>
        <fact predicate="arm-empty" args="?pl"/><fact predicate="turn" args="?pl"/>
      </state>
      <action name="unstack" from="free-block-on-block" to="holding-block">
        <add predicate="holding-by" args="?b ?pl"/>
        <add predicate="clear" args="?u"/>
        <delete predicate="on" args="?b ?u"/>
        <delete predicate="clear" args="?b"/>
        <delete predicate="arm-empty" args="?pl"/>
      </action>
      <state id="holding-block">
        <fact predicate="holding-by" args="?b ?pl"/>
      </state>
      <action name="put-down" from="holding-block" to="player-moved">
        <add predicate="on-table" args="?b"/>
        <add predicate="clear" args="?b"/>
        <add predicate="arm-empty" args="?pl"/>
        <add predicate="moved" args="?pl"/>
        <delete predicate="holding-by" args="?b ?pl"/>
        <delete predicate="turn" args="?pl"/>
      </action>
      <state id="holding-above-free-block">
        <fact predicate="holding-by" args="?b ?pl"/><fact predicate="clear" args="?u"/>
      </state>
      <action name="stack" from="holding-above-free-block" to="player-moved">
        <add predicate="on" args="?b ?u"/>
        <add predicate="clear" args="?b"/>
        <add predicate="arm-empty" args="?pl"/>
        <add predicate="moved" args="?pl"/>
        <delete predicate="holding-by" args="?b ?pl"/>
        <delete predicate="clear" args="?u"/>
        <delete predicate="turn" args="?pl"/>
      </action>
      <state id="player-moved">
        <fact predicate="moved" args="?pl"/><fact predicate="next-player" args="?pl ?other"/>
      </state>
      <action name="change-player" from="player-moved">
        <add predicate="turn" args="?other"/>
        <delete predicate="moved" args="?pl"/>
      </action>
    </enabling>

    <state id="game-on">
      <fact predicate="play-time"/>
    </state>
    <action name="finish-exercise" from="game-on">
      <delete predicate="play-time"/>
      <add predicate="exercise-finished"/>
    </action>
  </workflow>
  <problems>
    <problem name="tower-of-three">
      <objects>
        <object name="a" type="block"/><object name="b" type="block"/><object name="c" type="block"/>
        <object name="child" type="player"/><object name="nao" type="player"/>
      </objects>
      <init>
        <fact predicate="on-table" args="a"/><fact predicate="on" args="c a"/>
        <fact predicate="on-table" args="b"/>
        <fact predicate="clear" args="c"/><fact predicate="clear" args="b"/>
        <fact predicate="arm-empty" args="child"/><fact predicate="arm-empty" args="nao"/>
        <fact predicate="turn" args="child"/>
        <fact predicate="next-player" args="child nao"/><fact predicate="next-player" args="nao child"/>
      </init>
      <goal>
        <fact predicate="on" args="a b"/><fact predicate="on" args="b c"/>
        <fact predicate="exercise-finished"/>
      </goal>
    </problem>
  </problems>
</use-case>
