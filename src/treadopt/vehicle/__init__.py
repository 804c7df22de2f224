"""treadopt.vehicle."""
