<?xml version="1.0" encoding="UTF-8"?>
<!-- The motor-rehabilitation session of the paper's Figure 4 (Pulido et al. 2017):
     the robot detects and identifies the child, greets her, both go to the training
     area and the session starts (island 1); then the exercise loop of poses
     (island 2). If the patient leaves the training area, the robot searches for her
     and the session restarts at the beginning of the island it was in. -->
<use-case name="rehabilitation" format="1">
  <description>Non-contact upper-limb rehabilitation session for children, driven by a humanoid robot.</description>
  <types>
    <type name="agent"/>
    <type name="robot" parent="agent"/>
    <type name="patient" parent="agent"/>
    <type name="location"/>
    <type name="session"/>
    <type name="exercise"/>
  </types>
  <predicates>
    <predicate name="detected-patient" kind="sensed">
      <param name="robot" type="robot"/><param name="patient" type="patient"/>
    </predicate>
    <predicate name="identified-patient" kind="internal" persistent="true">
      <param name="robot" type="robot"/><param name="patient" type="patient"/>
    </predicate>
    <predicate name="greeted-patient" kind="internal">
      <param name="robot" type="robot"/><param name="patient" type="patient"/>
    </predicate>
    <predicate name="at-training-area" kind="sensed">
      <param name="agent" type="agent"/><param name="area" type="location"/>
    </predicate>
    <predicate name="started-session" kind="internal">
      <param name="robot" type="robot"/><param name="patient" type="patient"/><param name="session" type="session"/>
    </predicate>
    <predicate name="pose-executed" kind="internal">
      <param name="robot" type="robot"/><param name="exercise" type="exercise"/>
    </predicate>
    <predicate name="pose-corrected" kind="internal">
      <param name="robot" type="robot"/><param name="patient" type="patient"/><param name="exercise" type="exercise"/>
    </predicate>
    <predicate name="exercise-finished" kind="internal">
      <param name="robot" type="robot"/><param name="patient" type="patient"/><param name="exercise" type="exercise"/>
    </predicate>
    <predicate name="patient-left" kind="sensed">
      <param name="patient" type="patient"/>
    </predicate>
  </predicates>
  <functions>
    <function name="pose-counter" kind="internal"/>
    <function name="pose-number" kind="static">
      <param name="exercise" type="exercise"/>
    </function>
  </functions>

  <workflow start="waiting">
    <state id="waiting" label="robot waits for a patient"/>
    <action name="detect-patient" from="waiting" to="detected">
      <add predicate="detected-patient" args="?r ?p"/>
    </action>
    <state id="detected">
      <fact predicate="detected-patient" args="?r ?p"/>
    </state>
    <action name="identify-patient" from="detected" to="patient-known">
      <add predicate="identified-patient" args="?r ?p"/>
    </action>

    <island name="greeting" restoration-point="patient-known">
      <state id="patient-known">
        <fact predicate="detected-patient" args="?r ?p"/>
        <fact predicate="identified-patient" args="?r ?p"/>
      </state>
      <action name="greet-patient" from="patient-known" to="greeted">
        <add predicate="greeted-patient" args="?r ?p"/>
      </action>
      <state id="greeted">
        <fact predicate="detected-patient" args="?r ?p"/>
        <fact predicate="identified-patient" args="?r ?p"/>
        <fact predicate="greeted-patient" args="?r ?p"/>
      </state>
      <action name="go-to-training-area" from="greeted" to="ready-to-train">
        <add predicate="at-training-area" args="?r ?tr"/>
        <add predicate="at-training-area" args="?p ?tr"/>
      </action>
      <!-- Figure 3: the patient detected, identified and greeted; both at the training area. -->
      <state id="ready-to-train">
        <fact predicate="detected-patient" args="?r ?p"/>
        <fact predicate="identified-patient" args="?r ?p"/>
        <fact predicate="greeted-patient" args="?r ?p"/>
        <fact predicate="at-training-area" args="?r ?tr"/>
        <fact predicate="at-training-area" args="?p ?tr"/>
      </state>
      <action name="start-training" from="ready-to-train" to="exercise-ready">
        <add predicate="started-session" args="?r ?p ?s"/>
      </action>
    </island>

    <island name="exercise" restoration-point="exercise-ready">
      <!-- Figure 7, state 1: below the number of poses the loop goes on; at it, the exercise ends. -->
      <state id="exercise-ready">
        <fact predicate="started-session" args="?r ?p ?s"/>
      </state>
      <action name="execute-pose" from="exercise-ready" to="pose-shown">
        <add predicate="pose-executed" args="?r ?e"/>
      </action>
      <state id="pose-shown">
        <fact predicate="pose-executed" args="?r ?e"/>
      </state>
      <action name="correct-pose" from="pose-shown" to="pose-checked">
        <add predicate="pose-corrected" args="?r ?p ?e"/>
      </action>
      <state id="pose-checked">
        <fact predicate="pose-executed" args="?r ?e"/>
        <fact predicate="pose-corrected" args="?r ?p ?e"/>
      </state>
      <action name="finish-pose" from="pose-checked" to="exercise-ready">
        <delete predicate="pose-executed" args="?r ?e"/>
        <delete predicate="pose-corrected" args="?r ?p ?e"/>
      </action>
      <action name="finish-exercise" from="exercise-ready" to="exercise-done">
        <add predicate="exercise-finished" args="?r ?p ?e"/>
      </action>
      <state id="exercise-done">
        <fact predicate="exercise-finished" args="?r ?p ?e"/>
      </state>
    </island>

    <for-loop state="exercise-ready" counter="pose-counter" bound="pose-number" bound-args="?e"
              last="finish-pose" exit="finish-exercise"/>
  </workflow>

  <events>
    <event name="patient-left">
      <param name="p" type="patient"/>
      <unexpected>
        <add predicate="patient-left" args="?p"/>
        <delete predicate="at-training-area" args="?p ?tr"/>
        <delete predicate="detected-patient" args="?r ?p"/>
      </unexpected>
      <!-- Figure 9: search for the patient and bring her back to the training area. -->
      <corrective-action name="search-patient" x="400" y="400">
        <fact predicate="patient-left" args="?p"/>
        <fact predicate="at-training-area" args="?r ?tr"/>
        <delete predicate="patient-left" args="?p"/>
        <add predicate="detected-patient" args="?r ?p"/>
        <add predicate="at-training-area" args="?p ?tr"/>
      </corrective-action>
    </event>
  </events>

  <problems>
    <problem name="session-1">
      <objects>
        <object name="nao" type="robot"/>
        <object name="p1" type="patient"/>
        <object name="gym" type="location"/>
        <object name="s1" type="session"/>
        <object name="e1" type="exercise"/>
      </objects>
      <init>
        <fact predicate="at-training-area" args="nao gym"/>
        <value function="pose-number" args="e1" value="3"/>
      </init>
      <goal>
        <fact predicate="exercise-finished" args="nao p1 e1"/>
      </goal>
    </problem>
  </problems>
</use-case>
