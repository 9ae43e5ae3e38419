<?xml version="1.0" encoding="UTF-8"?>
<!-- A group quiz at a day centre: one robot, three residents in a circle. The robot opens the
     session and greets each resident (the welcome island), then asks questions in seat order,
     gives feedback and passes the turn, for two rounds (the quiz island), and says goodbye to
     each. The two islands recover in the two styles a therapist uses:
     * the welcome RESTARTS: an event there undoes every greeting (greeted is not persistent),
       so the robot greets everyone again;
     * the quiz RESUMES: whose turn it is (turn) and the questions already asked
       (questions-asked) are persistent, so the restorer leaves them alone; the interrupted
       question is asked again to the same resident and the rounds go on where they were.
     Events: a resident dozes off, a resident leaves the table, a loud noise. -->
<use-case name="group-quiz" format="1">
  <description>Group quiz for three residents of a day centre, led by a social robot, in seat order.</description>
  <types>
    <type name="robot"/>
    <type name="resident"/>
  </types>
  <predicates>
    <predicate name="resident-present" kind="sensed"><param name="resident" type="resident"/></predicate>
    <predicate name="resident-asleep" kind="sensed"><param name="resident" type="resident"/></predicate>
    <predicate name="resident-away" kind="sensed"><param name="resident" type="resident"/></predicate>
    <predicate name="noise" kind="sensed"/>
    <predicate name="next-seat" kind="static">
      <param name="resident" type="resident"/><param name="next" type="resident"/>
    </predicate>
    <predicate name="session-open" kind="internal" persistent="true"/>
    <predicate name="welcome-time" kind="internal"/>
    <predicate name="greeted" kind="internal">
      <param name="robot" type="robot"/><param name="resident" type="resident"/>
    </predicate>
    <predicate name="quiz-time" kind="internal"/>
    <predicate name="turn" kind="internal" persistent="true"><param name="resident" type="resident"/></predicate>
    <predicate name="question-open" kind="internal">
      <param name="robot" type="robot"/><param name="resident" type="resident"/>
    </predicate>
    <predicate name="answered" kind="internal">
      <param name="robot" type="robot"/><param name="resident" type="resident"/>
    </predicate>
    <predicate name="quiz-closed" kind="internal"/>
    <predicate name="said-goodbye" kind="internal" persistent="true">
      <param name="robot" type="robot"/><param name="resident" type="resident"/>
    </predicate>
  </predicates>
  <functions>
    <function name="questions-asked" kind="internal" persistent="true"/>
    <function name="questions" kind="static"/>
  </functions>

  <workflow start="waiting">
    <!-- Waiting means the session is not open yet: else the planner could open it again mid-quiz
         (after a restart of the welcome) to greet someone there. -->
    <state id="waiting">
      <fact predicate="session-open" negated="true"/>
    </state>
    <action name="open-session" from="waiting" to="welcome">
      <add predicate="session-open"/>
      <add predicate="welcome-time"/>
    </action>

    <!-- Restart style: nothing here is persistent, so an event undoes every greeting. -->
    <island name="welcome" restoration-point="welcome">
      <enabling predicate="welcome-time">
        <state id="welcome">
          <fact predicate="resident-present" args="?res"/>
        </state>
        <action name="greet-resident" from="welcome" to="welcome">
          <add predicate="greeted" args="?r ?res"/>
        </action>
      </enabling>
      <action name="start-quiz" from="welcome" to="quiz">
        <delete predicate="welcome-time"/>
        <add predicate="quiz-time"/>
      </action>
    </island>

    <!-- Resume style: the turn and the questions asked survive a restore. -->
    <island name="quiz" restoration-point="quiz">
      <enabling predicate="quiz-time">
        <state id="quiz">
          <fact predicate="resident-present" args="?res"/>
          <fact predicate="turn" args="?res"/>
        </state>
        <action name="ask-question" from="quiz" to="asked">
          <add predicate="question-open" args="?r ?res"/>
        </action>
        <state id="asked">
          <fact predicate="resident-present" args="?res"/>
          <fact predicate="turn" args="?res"/>
          <fact predicate="question-open" args="?r ?res"/>
        </state>
        <action name="give-feedback" from="asked" to="answered">
          <delete predicate="question-open" args="?r ?res"/>
          <add predicate="answered" args="?r ?res"/>
        </action>
        <state id="answered">
          <fact predicate="turn" args="?res"/>
          <fact predicate="answered" args="?r ?res"/>
          <fact predicate="next-seat" args="?res ?next"/>
        </state>
        <action name="pass-turn" from="answered" to="quiz">
          <delete predicate="answered" args="?r ?res"/>
          <delete predicate="turn" args="?res"/>
          <add predicate="turn" args="?next"/>
        </action>
      </enabling>
      <action name="end-quiz" from="quiz" to="closing">
        <delete predicate="quiz-time"/>
        <add predicate="quiz-closed"/>
      </action>
    </island>
    <for-loop state="quiz" counter="questions-asked" bound="questions" last="pass-turn" exit="end-quiz"/>

    <!-- The closing phase, outside every island: an event here is handled where it happens. -->
    <state id="closing">
      <fact predicate="quiz-closed"/>
      <fact predicate="resident-present" args="?res"/>
    </state>
    <action name="say-goodbye" from="closing" to="closing">
      <add predicate="said-goodbye" args="?r ?res"/>
    </action>
  </workflow>

  <events>
    <event name="resident-dozes">
      <param name="res" type="resident"/>
      <unexpected><add predicate="resident-asleep" args="?res"/></unexpected>
      <corrective-action name="wake-gently" x="300" y="400">
        <fact predicate="resident-asleep" args="?res"/>
        <delete predicate="resident-asleep" args="?res"/>
      </corrective-action>
    </event>
    <event name="resident-leaves">
      <param name="res" type="resident"/>
      <unexpected>
        <add predicate="resident-away" args="?res"/>
        <delete predicate="resident-present" args="?res"/>
      </unexpected>
      <corrective-action name="bring-back" x="460" y="400">
        <fact predicate="resident-away" args="?res"/>
        <delete predicate="resident-away" args="?res"/>
        <add predicate="resident-present" args="?res"/>
      </corrective-action>
    </event>
    <event name="loud-noise">
      <unexpected><add predicate="noise"/></unexpected>
      <corrective-action name="calm-group" x="620" y="400">
        <fact predicate="noise"/>
        <delete predicate="noise"/>
      </corrective-action>
    </event>
  </events>

  <problems>
    <problem name="three-residents">
      <objects>
        <object name="nao" type="robot"/>
        <object name="ann" type="resident"/>
        <object name="bob" type="resident"/>
        <object name="cid" type="resident"/>
      </objects>
      <init>
        <fact predicate="resident-present" args="ann"/>
        <fact predicate="resident-present" args="bob"/>
        <fact predicate="resident-present" args="cid"/>
        <fact predicate="next-seat" args="ann bob"/>
        <fact predicate="next-seat" args="bob cid"/>
        <fact predicate="next-seat" args="cid ann"/>
        <fact predicate="turn" args="ann"/>
        <value function="questions" value="6"/>
      </init>
      <goal>
        <fact predicate="greeted" args="nao ann"/>
        <fact predicate="greeted" args="nao bob"/>
        <fact predicate="greeted" args="nao cid"/>
        <fact predicate="quiz-closed"/>
        <fact predicate="said-goodbye" args="nao ann"/>
        <fact predicate="said-goodbye" args="nao bob"/>
        <fact predicate="said-goodbye" args="nao cid"/>
      </goal>
    </problem>
  </problems>
</use-case>
