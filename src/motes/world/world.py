"""World: named models, the couplings between them, and one written-out step sequence.

A frame from ``t`` to ``t_end``:

* **uncoupled** (no couplings): every model advances on its own step policy
  (:meth:`Model.advance`), one after another — each exactly as it would alone;
* **coupled**: lockstep steps of the smallest stable step of the models
  (:meth:`World.step_size`), each step the sequence of :meth:`World.step`:

  1. every coupling publishes at ``t`` (solids' boundary samples to the fluid);
  2. every model steps by ``dt``, in the world's order (the fluid first; each model runs
     its own between-step operators — colliders, emitters, drains — at the end of its
     step), and after each, every coupling may hand on what it produced (the fluid's
     reaction forces on the samples, to the solids that step next);
  3. every coupling exchanges at ``t + dt`` (absorption, transport, dripping).

  The last steps of a frame are evened out as the ODE driver does
  (:func:`motes.ode.driver.advance`): two even steps rather than a step and a sliver.

At the end of a frame the couplings publish once more, so observers and checkpoints see
every model and every record at the frame's time. Observers are called at frame 0 and
after every frame.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from typing import Any

from motes.ode.driver import NonFiniteStateError, StepSizeCollapseError
from motes.world.coupling import Coupling
from motes.world.model import Model

__all__ = ["Observer", "World", "WorldError"]

Observer = Callable[[Any], None]
"""Called once per frame (and once for the initial frame) with the world."""


class WorldError(RuntimeError):
    """The world cannot go on: a state blew up or a step size collapsed.

    Each model keeps its last good state (from the end of its last accepted step).
    """


def _close(a: float, b: float) -> bool:
    return abs(a - b) <= 1e-12 * max(1.0, abs(a), abs(b))


class World:
    """Models and couplings advanced frame by frame.

    Parameters
    ----------
    models : sequence of Model
        In step order; names must be unique. The first is the *primary* model: its
        particles are the run file's root arrays, the others go under ``models/<name>``.
    couplings : sequence of Coupling
    fps : float
        Frames per second of the output.
    observers : sequence of Observer

    Attributes
    ----------
    t : float
        Simulated time, s.
    frame : int
        Index of the last completed frame.
    """

    def __init__(self, models: Sequence[Model], couplings: Sequence[Coupling] = (), *,
                 fps: float = 30.0, observers: Sequence[Observer] = ()) -> None:
        if not fps > 0:
            raise ValueError(f"fps must be > 0, got {fps}")
        if not models:
            raise ValueError("a world needs at least one model")
        names = [model.name for model in models]
        if len(set(names)) != len(names):
            raise ValueError(f"model names must be unique, got {names}")
        self.models: dict[str, Model] = {model.name: model for model in models}
        self.couplings = list(couplings)
        self.fps = fps
        self.observers = list(observers)
        self.t = 0.0
        self.frame = 0
        self.coupled_steps = 0
        self._started = False

    @property
    def primary(self) -> Model:
        """The first model."""
        return next(iter(self.models.values()))

    @property
    def dim(self) -> int:
        """Spatial dimension (of the primary model)."""
        return self.primary.dim

    @property
    def steps(self) -> int:
        """Steps taken so far by the primary model."""
        return self.primary.steps

    @property
    def frame_dt(self) -> float:
        """Time between frames, s."""
        return 1.0 / self.fps

    def model(self, name: str) -> Model:
        """The model called ``name``."""
        try:
            return self.models[name]
        except KeyError:
            raise KeyError(f"no model {name!r}; the world has {list(self.models)}") from None

    def _notify(self) -> None:
        for observer in self.observers:
            observer(self)

    def step_size(self) -> float:
        """The smallest stable step of the models, s."""
        return min(model.stable_dt() for model in self.models.values())

    def step(self, t: float, dt: float) -> None:
        """One coupled step from ``t`` by ``dt``: publish, step every model (each followed by
        the couplings' hand-over), exchange."""
        for coupling in self.couplings:
            coupling.publish(t)
        for model in self.models.values():
            model.step(t, dt)
            for coupling in self.couplings:
                coupling.after(model, t, dt)
        for coupling in self.couplings:
            coupling.exchange(t + dt, dt)
        self.coupled_steps += 1

    def _advance_coupled(self, t: float, t_end: float) -> None:
        while not _close(t, t_end) and t < t_end:
            h = self.step_size()
            if not math.isfinite(h):
                h = t_end - t
            if h < 1e-14 * max(1.0, abs(t)):
                raise StepSizeCollapseError(f"step size collapsed to {h:.3g} at t={t:.6g}")
            if t + h > t_end or _close(t + h, t_end):
                h = t_end - t
            elif t + 2 * h > t_end and not _close(t + 2 * h, t_end):
                h = 0.5 * (t_end - t)  # two even steps rather than a step and a sliver
            t_next = t + h
            self.step(t, h)
            t = t_next

    def advance_frame(self) -> None:
        """Simulate up to the next frame time and notify the observers."""
        if not self._started:
            self._started = True
            self._notify()
        t_end = (self.frame + 1) * self.frame_dt
        try:
            if self.couplings:
                self._advance_coupled(self.t, t_end)
            else:
                for model in self.models.values():
                    model.advance(self.t, t_end)
        except NonFiniteStateError as error:
            raise WorldError(
                f"simulation blew up during frame {self.frame + 1} (t={self.t:.6g} s): {error}; "
                f"try a smaller dt or another method"
            ) from None
        except StepSizeCollapseError as error:
            raise WorldError(f"frame {self.frame + 1}: {error}") from None
        # Observers and checkpoints see one instant: every record handed over at t_end.
        for coupling in self.couplings:
            coupling.publish(t_end)
        self.t = t_end
        self.frame += 1
        self._notify()

    def run(self, *, frames: int | None = None, duration: float | None = None) -> None:
        """Simulate a number of frames, or for a duration in seconds (rounded to frames)."""
        if (frames is None) == (duration is None):
            raise ValueError("give exactly one of frames or duration")
        count = frames if frames is not None else round(float(duration) * self.fps)  # type: ignore[arg-type]
        if count < 0:
            raise ValueError("the number of frames must be ≥ 0")
        for _ in range(count):
            self.advance_frame()

    def state_dict(self) -> dict[str, Any]:
        """Clock, every model's and every coupling's state, at a frame boundary."""
        return {"t": self.t, "frame": self.frame, "started": self._started,
                "coupled_steps": self.coupled_steps,
                "models": {name: model.state_dict() for name, model in self.models.items()},
                # Keyed by position: checkpoints store dicts as groups, lists as JSON.
                "couplings": {str(k): c.state_dict() for k, c in enumerate(self.couplings)}}

    def load_state_dict(self, state: Mapping[str, Any]) -> None:
        """Restore :meth:`state_dict` (models first, then the couplings that join them)."""
        self.t = float(state["t"])
        self.frame = int(state["frame"])
        self._started = bool(state["started"])
        self.coupled_steps = int(state.get("coupled_steps", 0))
        models = state["models"]
        if set(models) != set(self.models):
            raise ValueError(f"the checkpoint holds models {sorted(models)}, the scene "
                             f"builds {sorted(self.models)}")
        for name, model in self.models.items():
            model.load_state_dict(models[name])
        couplings = state.get("couplings", {})
        for k, coupling in enumerate(self.couplings):
            coupling.load_state_dict(couplings.get(str(k), {}))

    def diagnostics(self) -> dict[str, float | int]:
        """The default ``diagnostics.csv`` row: clock, counts and energies of every model."""
        row: dict[str, float | int] = {"frame": self.frame, "time": self.t, "step": self.steps}
        kinetic = potential = 0.0
        for model in self.models.values():
            kinetic += model.kinetic_energy()
            potential += model.potential_energy(self.t)
        row["particles"] = self.primary.count()
        row.update({"kinetic": kinetic, "potential": potential, "total": kinetic + potential})
        return row
