"""treadopt.optimize: multi-population GA, evaluation backends, long runs.

The paper's MPGA (:func:`minimize`, :class:`MPGAConfig`) on any bounded
:class:`Problem`; serial, process and Dask backends; checkpoint / resume.
The profile-design problem of the paper lives in
:mod:`treadopt.optimize.problem` (imported on demand: it pulls in the
vehicle model).
"""

from treadopt.optimize.backends import DaskBackend, ProcessBackend, SerialBackend
from treadopt.optimize.base import Evaluation, EvaluationBatch, FunctionProblem, Problem
from treadopt.optimize.benchmarks_fn import BENCHMARKS, VectorProblem, benchmark_problem
from treadopt.optimize.mpga import (
    MPGA,
    History,
    MPGAConfig,
    MPGAResult,
    Progress,
    minimize,
    resume,
)

__all__ = [
    "BENCHMARKS",
    "MPGA",
    "DaskBackend",
    "Evaluation",
    "EvaluationBatch",
    "FunctionProblem",
    "History",
    "MPGAConfig",
    "MPGAResult",
    "ProcessBackend",
    "Problem",
    "Progress",
    "SerialBackend",
    "VectorProblem",
    "benchmark_problem",
    "minimize",
    "resume",
]
