"""The 68-FM-125 LM attitude processor: preprocessor, observation model, convergence
processor and supervisor."""

from .consider import consider_sensitivity, lm_position_partials
from .gravity_check import GravityCheck, GravityVector, check_lm_stationary
from .model import LmVector, Observations, WeightModel, build_observations, evaluate
from .preprocess import RawBatch, WorkingBatch, make_working_batch
from .processor import ProcessorOptions, Solution, Status, solve
from .supervisor import AttitudeResult, estimate_attitude, start_attitude

__all__ = [
    "AttitudeResult", "GravityCheck", "GravityVector", "LmVector", "Observations",
    "ProcessorOptions", "RawBatch", "Solution", "Status", "WeightModel", "WorkingBatch",
    "build_observations", "check_lm_stationary", "consider_sensitivity", "lm_position_partials", "estimate_attitude", "evaluate",
    "make_working_batch", "solve", "start_attitude",
]
