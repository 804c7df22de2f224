"""treadopt.report."""
