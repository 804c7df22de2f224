"""Exceptions raised by treadopt.

Every error names the offending input, its value and the valid range, so an
engineer can fix the call without reading the source.
"""

from __future__ import annotations


class TreadoptError(Exception):
    """Base class of all treadopt errors."""


class InputError(TreadoptError, ValueError):
    """An argument is outside its valid range or of the wrong form.

    ``unit`` (optional) is written after the value, so that an error about a
    command-line option reads in the unit the user typed
    (``--speed-kmh = -5 km/h is invalid; valid: (0, 400] km/h``).
    """

    def __init__(self, name: str, value: object, valid: str, detail: str = "", *,
                 unit: str = ""):
        self.name = name
        self.value = value
        self.valid = valid
        self.detail = detail
        self.unit = unit
        shown = f"{value:g}" if isinstance(value, float) and unit else repr(value)
        msg = f"{name} = {shown}{' ' + unit if unit else ''} is invalid; valid: {valid}"
        if detail:
            msg += f" ({detail})"
        super().__init__(msg)

    def __reduce__(self):
        # picklable with its fields, so that it crosses a process pool intact
        return (_rebuild_input_error,
                (type(self), self.name, self.value, self.valid, self.detail, self.unit))


def _rebuild_input_error(cls, name, value, valid, detail, unit):
    return cls(name, value, valid, detail, unit=unit)


class OutputError(InputError):
    """An output location cannot be used (an existing file, a read-only folder ...)."""


class ProfileError(TreadoptError, ValueError):
    """A profile definition or its data points are malformed."""


class ProfileFormatError(ProfileError):
    """A profile file could not be parsed; names the file and line."""

    def __init__(self, path: object, line: int | None, detail: str):
        self.path = path
        self.line = line
        self.detail = detail
        where = f"{path}" if line is None else f"{path}, line {line}"
        super().__init__(f"{where}: {detail}")

    def __reduce__(self):
        return (type(self), (self.path, self.line, self.detail))


class InfeasibleProfileError(ProfileError):
    """A design vector has no valid tangent-arc profile (constraints g1/g2).

    An optimiser catches this to mark the individual inferior.
    """

    def __init__(self, constraint: str, detail: str):
        self.constraint = constraint
        self.detail = detail
        super().__init__(f"infeasible profile ({constraint}): {detail}")

    def __reduce__(self):
        return (type(self), (self.constraint, self.detail))


class ContactError(TreadoptError):
    """Rigid contact or contact mechanics could not be evaluated."""


class NonConvexContactError(ContactError, ValueError):
    """Hertz contact with a non-positive curvature sum (conformal/concave)."""


class SimulationError(TreadoptError):
    """A simulation could not be set up (a run that blows up returns a status)."""


class RunNotOkError(SimulationError):
    """A run ended without status "ok" (derailed, lift-off, blew up), so its result
    cannot be assessed; the command line exits with status 1 (not 2: the input was valid)."""


class ConfigError(TreadoptError, ValueError):
    """A TOML configuration file is malformed or has unknown keys."""
