"""The ROS ring: each node a thin adapter over its decisions class, and what every node shares.

The sealed envelope and replay guard, the QoS of each delivery, the node base
class (parameters, memory journal, logs, the spin loop), the process guards, and
one module per node under :mod:`pelea_py.ros.nodes`. Decisions are not made here:
they are the core's.
"""
