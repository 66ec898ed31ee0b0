"""``motes lab validation``: motes against things no one here made.

Every case compares a run of motes with an analytic solution, a conservation law, a
published measurement or another code's output (:mod:`motes.lab.validation.case` says how
to add one). :data:`CASES` is the registry, in the order the report lists them;
:func:`motes.lab.validation.suite.run_suite` runs them and
:mod:`motes.lab.validation.report` writes the report.
"""

from motes.lab.validation.buoyancy import ArchimedesSlab, HeavySlabRests, NeutralBuoyancy
from motes.lab.validation.case import Figure, Outcome, Series, UnavailableError, ValidationCase
from motes.lab.validation.chains import HangingChain
from motes.lab.validation.flocks import VicsekTransition
from motes.lab.validation.fluids import DamBreakMartinMoyce, DamBreakMPS, Hydrostatic
from motes.lab.validation.integrators import (
    EulerOrder,
    EulerStability,
    KeplerInvariants,
    MidpointOrder,
    RK4Order,
)
from motes.lab.validation.lennard_jones import (
    LammpsRuns,
    StepHundredPublished,
    StepZero4000,
    StepZero32000,
)
from motes.lab.validation.porous import CapillaryRise, PondedSlab, Sorptivity
from motes.lab.validation.rigid import IncLineFriction, MeshInertia, TorqueFreeTumbling
from motes.lab.validation.seepage import GreenAmptSoakIn, PondThroughSlab
from motes.lab.validation.settling import TerminalVelocity
from motes.lab.validation.squeeze import SqueezeRelease
from motes.lab.validation.surfaces import SurfaceVolume
from motes.lab.validation.wet_cloth import ClothSag

__all__ = ["CASES", "Figure", "Outcome", "Series", "UnavailableError", "ValidationCase"]

CASES: dict[str, type[ValidationCase]] = {case.name: case for case in (
    EulerOrder, MidpointOrder, RK4Order, EulerStability, KeplerInvariants,
    StepZero32000, StepZero4000, StepHundredPublished, LammpsRuns,
    Hydrostatic, DamBreakMPS, DamBreakMartinMoyce, ArchimedesSlab, NeutralBuoyancy,
    HeavySlabRests, TerminalVelocity,
    Sorptivity, PondedSlab, CapillaryRise, PondThroughSlab, GreenAmptSoakIn,
    SqueezeRelease, ClothSag,
    VicsekTransition,
    TorqueFreeTumbling, IncLineFriction, MeshInertia, HangingChain,
    SurfaceVolume,
)}
"""Every validation case by name, in report order."""
