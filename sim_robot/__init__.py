"""The simulated robot: ground-truth world, commands with durations, exogenous events."""
