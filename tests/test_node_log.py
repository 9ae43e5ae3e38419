"""A node's log lines: what rclpy's logger writes (severity, time, node, message), by pelea's cheaper path."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

from pelea_py.ros.node import ros_environment

ROOT = Path(__file__).resolve().parent.parent

NODE = """
import rclpy
from pelea_py.ros.node_log import NodeLog
rclpy.init()
node = rclpy.create_node("sim_robot", enable_rosout=False)
log = NodeLog(node.get_logger().name)
node.get_logger().info("by rclpy")
log.info("exogenous event patient-left p1")
for _ in range(3):
    log.warning("could not keep which messages it took", once=True)
    log.warning("rejected an event", once=True)  # another call site: its own first line
log.error("no catalogue entry for (greet-patient nao p1)")
node.destroy_node()
rclpy.shutdown()
"""


def test_log_lines_read_like_rclpys_and_once_means_once(tmp_path):
    env = ros_environment(93, log_dir=tmp_path / "ros-log")
    env["RCUTILS_LOGGING_BUFFERED_STREAM"] = "0"
    env["RCUTILS_CONSOLE_OUTPUT_FORMAT"] = "[{severity}] [{time}] [{name}]: {message} @{file_name}:{line_number}"
    env["PYTHONPATH"] = str(ROOT) + os.pathsep + env.get("PYTHONPATH", "")
    done = subprocess.run([sys.executable, "-c", NODE], env=env, capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    lines = [line for line in done.stderr.splitlines() if line.startswith("[")]
    shape = r"\[(INFO|WARN|ERROR)\] \[\d+\.\d+\] \[sim_robot\]: "
    # Each line names the line of the script that logged it, as rclpy's own does.
    assert [re.sub(r"@.*<string>", "@<string>", re.sub(shape, "", line)) for line in lines] == [
        "by rclpy @<string>:7", "exogenous event patient-left p1 @<string>:8",
        "could not keep which messages it took @<string>:10", "rejected an event @<string>:11",
        "no catalogue entry for (greet-patient nao p1) @<string>:12"]
    assert all(re.match(shape, line) for line in lines)
    assert len({re.search(r"@(.*):", line).group(1) for line in lines}) == 1  # the file spelled as rclpy does
    assert [re.match(shape, line).group(1) for line in lines] == ["INFO", "INFO", "WARN", "WARN", "ERROR"]
    ros_log = "".join(p.read_text() for p in (tmp_path / "ros-log").glob("*.log"))
    assert "exogenous event patient-left p1" in ros_log  # and in ROS's own log file, as rclpy's lines are
