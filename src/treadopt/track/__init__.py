"""treadopt.track."""
