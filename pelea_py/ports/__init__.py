"""Ports: what the core needs from the outside world, as protocols — a robot, a planner.

A robot driver (:mod:`pelea_py.ports.robot`) performs the commands of a step and
says how it went; a planner (:mod:`pelea_py.ports.planner`) plans from a state.
Each has a registry of names, so a session chooses one with a parameter and a new
one plugs in without a change to the nodes.
"""
