"""treadopt.optimize."""
