"""The core: what the architecture decides, in plain Python, knowing nothing of ROS.

Payloads and their codec, states, the task (unified-planning does the semantics),
the use case and its catalogues, the topic table, and one *decisions* class per
role — monitoring, execution, decision support, highToLow/lowToHigh and the
robot's side of the protocol — each taking inputs and returning the messages to
send (:class:`pelea_py.core.outgoing.Outgoing`). Nothing here imports ``rclpy``,
directly or through another module (``make lint`` checks it).
"""
