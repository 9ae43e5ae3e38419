cmake_minimum_required(VERSION 3.8)
project(pelea_skills)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(std_msgs REQUIRED)
find_package(Python3 REQUIRED COMPONENTS Interpreter Development)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/IdsList.msg"
  "msg/Placement.msg"
  "msg/Placements.msg"
  "msg/TableScene.msg"
  "action/Say.action"
  "action/NavigateTo.action"
  "action/LookAt.action"
  "action/LookForHuman.action"
  "action/PlayMotion.action"
  "action/Manipulate.action"
  DEPENDENCIES action_msgs std_msgs)

# The ROS wheels were built in a manylinux image: their exported Python targets name that image's
# Python headers (/opt/python/...), which no machine has. Point them at this interpreter's.
foreach(dependency action_msgs std_msgs builtin_interfaces unique_identifier_msgs service_msgs)
  if(TARGET ${dependency}::${dependency}__rosidl_generator_py)
    set_target_properties(${dependency}::${dependency}__rosidl_generator_py
      PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${Python3_INCLUDE_DIRS}")
  endif()
endforeach()

ament_package()
