"""treadopt.contact."""
