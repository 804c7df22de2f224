"""treadopt.track: line alignment/cant and track irregularities.

``Line`` (sections ``Straight``, ``Transition``, ``Circular``) gives curvature,
cant and heading as vectorised functions of distance; ``presets`` holds the
paper's lines; ``spectra`` the irregularity PSDs and ``irregularity`` the
``TrackIrregularity`` samples (``synthesize``, ``ideal``, ``lateral_kink``,
``from_csv``).
"""

from treadopt.track import presets, spectra
from treadopt.track.alignment import (
    Circular,
    Line,
    LineSamples,
    Straight,
    Transition,
    balance_speed,
    cant_deficiency,
    unbalanced_lateral_acceleration,
)
from treadopt.track.irregularity import (
    TrackIrregularity,
    from_csv,
    ideal,
    lateral_kink,
    synthesize,
    to_csv,
    welch_psd,
)
from treadopt.track.spectra import Spectrum, get_spectrum, spectrum_names

__all__ = [
    "Circular",
    "Line",
    "LineSamples",
    "Straight",
    "TrackIrregularity",
    "Transition",
    "balance_speed",
    "cant_deficiency",
    "from_csv",
    "ideal",
    "lateral_kink",
    "presets",
    "Spectrum",
    "get_spectrum",
    "spectra",
    "spectrum_names",
    "synthesize",
    "welch_psd",
    "to_csv",
    "unbalanced_lateral_acceleration",
]
