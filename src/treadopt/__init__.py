"""treadopt: railway wheel tread profile design and optimisation.

Layers (dependencies flow one way): profiles -> contact -> track -> vehicle
-> assess -> optimize -> report/cli.  SI units inside (m, N, s, kg, rad).
"""

__version__ = "0.1.0"
