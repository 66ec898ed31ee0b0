"""The integrator lab: convergence order, stability and vector-field studies."""

from motes.lab.convergence import ConvergenceStudy, fit_order, run_convergence
from motes.lab.field import FieldStudy, run_field
from motes.lab.stability import StabilityStudy, run_stability

__all__ = [
    "ConvergenceStudy",
    "FieldStudy",
    "StabilityStudy",
    "fit_order",
    "run_convergence",
    "run_field",
    "run_stability",
]
