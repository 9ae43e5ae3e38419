"""A robot made only of standard ROS 2 parts: skill action servers and typed sensor topics (knows nothing of pelea)."""
