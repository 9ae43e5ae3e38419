<?xml version="1.0" encoding="UTF-8"?>
<!-- IPC logistics (STRIPS track of IPC 2000), the paper's Figure 14. Untyped, with the IPC
     names: object kinds are static predicates such as (package ?obj) and (truck ?truck). -->
<use-case name="logistics" format="1">
  <description>Packages move between locations by truck within a city and by airplane between airports.</description>
  <predicates>
    <predicate name="package" kind="static"><param name="obj"/></predicate>
    <predicate name="truck" kind="static"><param name="truck"/></predicate>
    <predicate name="airplane" kind="static"><param name="airplane"/></predicate>
    <predicate name="airport" kind="static"><param name="airport"/></predicate>
    <predicate name="location" kind="static"><param name="loc"/></predicate>
    <predicate name="in-city" kind="static"><param name="obj"/><param name="city"/></predicate>
    <predicate name="city" kind="static"><param name="city"/></predicate>
    <predicate name="at" kind="sensed"><param name="obj"/><param name="loc"/></predicate>
    <predicate name="in" kind="sensed"><param name="obj"/><param name="vehicle"/></predicate>
  </predicates>
  <workflow>
    <state id="package-beside-truck">
      <fact predicate="package" args="?obj"/><fact predicate="truck" args="?truck"/>
      <fact predicate="location" args="?loc"/>
      <fact predicate="at" args="?truck ?loc"/><fact predicate="at" args="?obj ?loc"/>
    </state>
    <action name="load-truck" from="package-beside-truck" to="package-in-truck">
      <delete predicate="at" args="?obj ?loc"/>
      <add predicate="in" args="?obj ?truck"/>
    </action>
    <state id="package-in-truck">
      <fact predicate="package" args="?obj"/><fact predicate="truck" args="?truck"/>
      <fact predicate="location" args="?loc"/>
      <fact predicate="at" args="?truck ?loc"/><fact predicate="in" args="?obj ?truck"/>
    </state>
    <action name="unload-truck" from="package-in-truck" to="package-beside-truck">
      <delete predicate="in" args="?obj ?truck"/>
      <add predicate="at" args="?obj ?loc"/>
    </action>
    <state id="package-beside-airplane">
      <fact predicate="package" args="?obj"/><fact predicate="airplane" args="?airplane"/>
      <fact predicate="location" args="?loc"/>
      <fact predicate="at" args="?obj ?loc"/><fact predicate="at" args="?airplane ?loc"/>
    </state>
    <action name="load-airplane" from="package-beside-airplane" to="package-in-airplane">
      <delete predicate="at" args="?obj ?loc"/>
      <add predicate="in" args="?obj ?airplane"/>
    </action>
    <state id="package-in-airplane">
      <fact predicate="package" args="?obj"/><fact predicate="airplane" args="?airplane"/>
      <fact predicate="location" args="?loc"/>
      <fact predicate="in" args="?obj ?airplane"/><fact predicate="at" args="?airplane ?loc"/>
    </state>
    <action name="unload-airplane" from="package-in-airplane" to="package-beside-airplane">
      <delete predicate="in" args="?obj ?airplane"/>
      <add predicate="at" args="?obj ?loc"/>
    </action>
    <state id="truck-in-city">
      <fact predicate="truck" args="?truck"/><fact predicate="location" args="?loc-from"/>
      <fact predicate="location" args="?loc-to"/><fact predicate="city" args="?city"/>
      <fact predicate="at" args="?truck ?loc-from"/>
      <fact predicate="in-city" args="?loc-from ?city"/><fact predicate="in-city" args="?loc-to ?city"/>
    </state>
    <action name="drive-truck" from="truck-in-city" to="truck-in-city">
      <delete predicate="at" args="?truck ?loc-from"/>
      <add predicate="at" args="?truck ?loc-to"/>
    </action>
    <state id="airplane-at-airport">
      <fact predicate="airplane" args="?airplane"/><fact predicate="airport" args="?loc-from"/>
      <fact predicate="airport" args="?loc-to"/><fact predicate="at" args="?airplane ?loc-from"/>
    </state>
    <action name="fly-airplane" from="airplane-at-airport" to="airplane-at-airport">
      <delete predicate="at" args="?airplane ?loc-from"/>
      <add predicate="at" args="?airplane ?loc-to"/>
    </action>
  </workflow>
  <problems>
    <!-- A one-city, one-package problem; the IPC problem files run against the domain as they are. -->
    <problem name="deliver-one">
      <objects>
        <object name="obj1"/><object name="tru1"/><object name="pos1"/><object name="apt1"/><object name="cit1"/>
      </objects>
      <init>
        <fact predicate="package" args="obj1"/><fact predicate="truck" args="tru1"/>
        <fact predicate="location" args="pos1"/><fact predicate="location" args="apt1"/>
        <fact predicate="airport" args="apt1"/><fact predicate="city" args="cit1"/>
        <fact predicate="in-city" args="pos1 cit1"/><fact predicate="in-city" args="apt1 cit1"/>
        <fact predicate="at" args="tru1 pos1"/><fact predicate="at" args="obj1 pos1"/>
      </init>
      <goal><fact predicate="at" args="obj1 apt1"/></goal>
    </problem>
  </problems>
</use-case>
