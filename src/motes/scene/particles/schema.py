"""``model = "particles"`` scenes: particle groups, forces, colliders, constraints and
emitters (the foundation)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Literal

from pydantic import Field, model_validator

from motes.scene.common import (
    ItemError,
    NonNegative,
    SceneBase,
    SimulationSettings,
    check_budget,
)
from motes.scene.particles.colliders import ColliderSpec
from motes.scene.particles.constraints import ConstraintSpec, FeedbackSettings
from motes.scene.particles.emitters import EmitterSpec, LifeSpec, RingsSpec
from motes.scene.particles.forces import ForceSpec
from motes.scene.particles.groups import GroupSpec

if TYPE_CHECKING:
    from motes.scene.built import BuiltScene

__all__ = ["ParticleScene"]


class ParticleScene(SceneBase):
    """``model = "particles"``: particle groups, forces and colliders (the foundation)."""

    model: Literal["particles"] = "particles"
    simulation: SimulationSettings = SimulationSettings(dt=0.01)
    """Integrator and frame schedule."""
    dim: Literal[2, 3] = 3
    """Spatial dimension, 2 or 3."""
    particles: list[GroupSpec] = Field(default_factory=list)
    """Particle groups, added in order (indices count across groups)."""
    emitters: list[EmitterSpec] = Field(default_factory=list)
    """Particle sources (Reeves); each gets its own generator from the scene seed."""
    rings: list[RingsSpec] = Field(default_factory=list)
    """Hierarchies of emitters spreading over a sphere (the Genesis effect)."""
    life: LifeSpec | None = None
    """Ramps and death rules for emitted particles."""
    forces: list[ForceSpec] = Field(default_factory=list)
    """Forces acting on every particle."""
    colliders: list[ColliderSpec] = Field(default_factory=list)
    """Shapes particles bounce off."""
    neighbor_skin: NonNegative = 0.3
    """Verlet skin of the neighbour search used by pair forces, m."""
    constraints: list[ConstraintSpec] = Field(default_factory=list)
    """Hard constraints (Lagrange multipliers; chain groups add their rods)."""
    constraint_feedback: FeedbackSettings = FeedbackSettings()
    """Feedback against constraint drift."""

    def _vectors(self) -> list[tuple[tuple[str | int, ...], list[float]]]:
        """Every per-axis vector of the scene with its key path."""
        found: list[tuple[tuple[str | int, ...], list[float]]] = []
        for table, items in (("particles", self.particles), ("forces", self.forces),
                             ("colliders", self.colliders), ("emitters", self.emitters),
                             ("rings", self.rings), ("constraints", self.constraints)):
            for index, item in enumerate(items):
                for name in getattr(item, "vector_fields", ()):
                    value = getattr(item, name)
                    if value is not None:
                        found.append(((table, index, name), value))
        for index, group in enumerate(self.particles):
            found.extend((("particles", index, *key), vector) for key, vector in group.vectors())
        return found

    def particle_count(self) -> int:
        """Particles over all groups."""
        return sum(group.particle_count() for group in self.particles)

    @model_validator(mode="after")
    def _consistent(self) -> ParticleScene:
        # Cross-references only: each item checks its own keys where it is declared.
        if not self.particles and not self.emitters and not self.rings:
            raise ValueError("a scene needs [[particles]], [[emitters]] or [[rings]]")
        for loc, vector in self._vectors():
            if len(vector) != self.dim:
                raise ItemError(loc, f"must have {self.dim} components (dim = {self.dim}), "
                                     f"got {len(vector)}")
        for name in ("position", "target", "up"):
            vector = getattr(self.render.camera, name)
            if vector is not None and len(vector) != 3:
                raise ValueError(f"render.camera.{name} must have 3 components")
        count = self.particle_count()
        check_budget(count)
        run = self.simulation
        duration, step = run.frames / run.fps, run.dt or 1.0 / run.fps
        emitted: list[tuple[tuple[str | int, ...], float]] = [
            (("emitters", k), e.peak_particles(duration, step))
            for k, e in enumerate(self.emitters)]
        emitted += [(("rings", k), r.rings * r.per_ring * r.child.peak_particles(duration, step))
                    for k, r in enumerate(self.rings)]
        if self.life is not None and self.life.burst is not None:
            # Every emitted particle bursts where it dies, and dies at most as fast as it
            # was born: a shell rate × a spark count can ask for billions.
            deaths = (sum(e.peak_rate(duration) for e in self.emitters)
                      + sum(r.rings * r.per_ring * r.child.peak_rate(duration)
                            for r in self.rings))
            emitted.append((("life", "burst"),
                            self.life.burst.peak_sparks(deaths, duration, step)))
        for loc, peak in emitted:
            try:
                check_budget(int(min(count + peak, 2**62)))
            except ValueError as error:
                raise ItemError(loc, f"emits up to {peak:.3g} particles alive at once: "
                                     f"{error}") from None
        try:
            check_budget(int(min(count + sum(peak for _, peak in emitted), 2**62)))
        except ValueError as error:
            raise ItemError(("emitters",), f"the emitters together: {error}") from None
        for index, group in enumerate(self.particles):
            problem = group.check(self.dim)
            if problem:
                raise ItemError(("particles", index), problem)
        for index, force in enumerate(self.forces):
            problem = force.check(count)
            if problem:
                raise ItemError(("forces", index), problem)
        for index, constraint in enumerate(self.constraints):
            if any(i >= count for i in constraint.particles_used()):
                raise ItemError(("constraints", index),
                                f"particle index out of range for {count} particles")
        if (self.constraints or any(g.constrained for g in self.particles)) \
                and self.simulation.method == "backward_euler":
            raise ValueError("hard constraints need an explicit method (simulation.method); "
                             "backward_euler takes cloth pins, not constraints")
        return self

    def build(self) -> BuiltScene:
        from motes.scene.particles.build import build_particle_scene

        return build_particle_scene(self)
