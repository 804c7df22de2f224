"""treadopt.assess."""
