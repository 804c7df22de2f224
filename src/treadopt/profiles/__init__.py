"""treadopt.profiles: wheel and rail profile geometry, built-in library, file formats.

See docs/conventions.md for the coordinate frame (metres, right-side frame).

* :mod:`treadopt.profiles.core` - segments and the immutable :class:`Profile`;
* :mod:`treadopt.profiles.library` - built-ins ``names()`` / ``get(name)``;
* :mod:`treadopt.profiles.lm` - tangent-arc constructions (LM, LMA, cones);
* :mod:`treadopt.profiles.io` - ``read_profile``, ``write_csv``, ``write_simpack``;
* :mod:`treadopt.profiles.measures` - flange height / thickness / qR.
"""

from treadopt.profiles.core import Arc, Line, Polynomial, Profile, SplinePiece

__all__ = ["Arc", "Line", "Polynomial", "Profile", "SplinePiece"]
