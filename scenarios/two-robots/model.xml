<?xml version="1.0" encoding="UTF-8"?>
<!-- Two robots in one session: a social robot (a NAO) finds and greets the child in the playroom while a
     carrier robot fetches the ball from the store and brings it; then the NAO plays with the child. Each
     robot's actions go to its own skill servers (catalogues/two-robots/skill_robots.yaml). If the child
     leaves, the NAO calls them back and the game phase starts again. -->
<use-case name="two-robots" format="1">
  <description>A social robot greets and plays with a child; a second robot fetches the ball for them.</description>
  <types>
    <type name="robot"/>
    <type name="social-robot" parent="robot"/>
    <type name="carrier-robot" parent="robot"/>
    <type name="child"/>
    <type name="item"/>
    <type name="location"/>
    <type name="store" parent="location"/>
    <type name="playroom" parent="location"/>
  </types>
  <predicates>
    <predicate name="detected" kind="sensed">
      <param name="robot" type="social-robot"/><param name="child" type="child"/>
    </predicate>
    <predicate name="greeted" kind="internal" persistent="true">
      <param name="robot" type="social-robot"/><param name="child" type="child"/>
    </predicate>
    <predicate name="robot-at" kind="sensed">
      <param name="robot" type="robot"/><param name="place" type="location"/>
    </predicate>
    <predicate name="kept-in" kind="static">
      <param name="item" type="item"/><param name="store" type="store"/>
    </predicate>
    <predicate name="carrying" kind="internal" persistent="true">
      <param name="robot" type="carrier-robot"/><param name="item" type="item"/>
    </predicate>
    <predicate name="delivered" kind="internal" persistent="true">
      <param name="item" type="item"/><param name="room" type="playroom"/>
    </predicate>
    <predicate name="played" kind="internal">
      <param name="robot" type="social-robot"/><param name="child" type="child"/><param name="item" type="item"/>
    </predicate>
    <predicate name="child-left" kind="sensed">
      <param name="child" type="child"/>
    </predicate>
  </predicates>

  <workflow start="waiting">
    <state id="waiting" label="the child arrives"/>
    <action name="detect-child" from="waiting" to="child-seen">
      <add predicate="detected" args="?s ?c"/>
    </action>
    <state id="child-seen">
      <fact predicate="detected" args="?s ?c"/>
    </state>
    <action name="greet-child" from="child-seen" to="child-greeted">
      <add predicate="greeted" args="?s ?c"/>
    </action>
    <state id="child-greeted" label="the carrier sets off">
      <fact predicate="greeted" args="?s ?c"/>
      <fact predicate="kept-in" args="?i ?st"/>
      <fact predicate="robot-at" args="?k ?home"/>
    </state>
    <action name="fetch-item" from="child-greeted" to="item-fetched">
      <delete predicate="robot-at" args="?k ?home"/>
      <add predicate="robot-at" args="?k ?st"/>
      <add predicate="carrying" args="?k ?i"/>
    </action>
    <state id="item-fetched">
      <fact predicate="carrying" args="?k ?i"/>
      <fact predicate="robot-at" args="?k ?st"/>
      <fact predicate="greeted" args="?s ?c"/>
    </state>
    <action name="bring-item" from="item-fetched" to="item-here">
      <delete predicate="robot-at" args="?k ?st"/>
      <delete predicate="carrying" args="?k ?i"/>
      <add predicate="robot-at" args="?k ?pr"/>
      <add predicate="delivered" args="?i ?pr"/>
    </action>
    <island name="game" restoration-point="item-here">
      <state id="item-here" label="the ball is here">
        <fact predicate="delivered" args="?i ?pr"/>
        <fact predicate="detected" args="?s ?c"/>
      </state>
      <action name="play-game" from="item-here" to="played">
        <add predicate="played" args="?s ?c ?i"/>
      </action>
      <state id="played">
        <fact predicate="played" args="?s ?c ?i"/>
      </state>
    </island>
  </workflow>

  <events>
    <event name="child-left">
      <param name="c" type="child"/>
      <unexpected>
        <add predicate="child-left" args="?c"/>
        <delete predicate="detected" args="?s ?c"/>
      </unexpected>
      <corrective-action name="call-child-back" x="760" y="380">
        <fact predicate="child-left" args="?c"/>
        <delete predicate="child-left" args="?c"/>
        <add predicate="detected" args="?s ?c"/>
      </corrective-action>
    </event>
  </events>

  <problems>
    <problem name="playtime">
      <objects>
        <object name="nao" type="social-robot"/>
        <object name="tiago" type="carrier-robot"/>
        <object name="c1" type="child"/>
        <object name="ball" type="item"/>
        <object name="store1" type="store"/>
        <object name="dock" type="location"/>
        <object name="playroom1" type="playroom"/>
      </objects>
      <init>
        <fact predicate="kept-in" args="ball store1"/>
        <fact predicate="robot-at" args="nao playroom1"/>
        <fact predicate="robot-at" args="tiago dock"/>
      </init>
      <goal>
        <fact predicate="played" args="nao c1 ball"/>
      </goal>
    </problem>
  </problems>
</use-case>
