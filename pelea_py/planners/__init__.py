"""The planners behind the planner port: Kairos in-process, unified-planning's engines, and their chain."""
