"""pelea-py: a PELEA-style plan-execute-monitor architecture on ROS 2 Jazzy."""
