"""treadopt.profiles."""
