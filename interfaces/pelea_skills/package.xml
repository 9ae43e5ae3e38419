<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>pelea_skills</name>
  <version>0.1.0</version>
  <description>Robot skills as ROS 2 actions (say, navigate_to, look_at, look_for_human, play_motion) and a
    person-tracking message, shaped like the ROS4HRI skills draft: what pelea's examples and tests drive.</description>
  <maintainer email="pelea-py@example.org">pelea-py</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>ament_cmake</buildtool_depend>
  <buildtool_depend>rosidl_default_generators</buildtool_depend>
  <depend>action_msgs</depend>
  <depend>std_msgs</depend>
  <exec_depend>rosidl_default_runtime</exec_depend>
  <member_of_group>rosidl_interface_packages</member_of_group>
  <export><build_type>ament_cmake</build_type></export>
</package>
