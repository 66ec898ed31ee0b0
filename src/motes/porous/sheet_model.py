"""PorousSheetModel: the water of porous cloths, as a world model.

The model moves water along each sheet (:meth:`PorousSheet.transport`) as the world
steps; where the sheet is and how heavy its nodes are is the cloth's, joined by the wet
cloth coupling (:class:`motes.coupling.WetCloth`).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from motes.porous.sheet import PorousSheet
from motes.world.model import Model

__all__ = ["PorousSheetModel"]


class PorousSheetModel(Model):
    """Porous sheets and their water.

    Parameters
    ----------
    sheets : sequence of PorousSheet
    name : str
    """

    def __init__(self, sheets: Sequence[PorousSheet], *, name: str = "cloth_water") -> None:
        if not sheets:
            raise ValueError("a porous sheet model needs at least one sheet")
        self.sheets, self.name = list(sheets), name
        self.dim = 3
        self.t = 0.0

    def step(self, t: float, dt: float) -> None:
        """Water moves along every sheet for ``dt``."""
        for sheet in self.sheets:
            sheet.transport(dt)
        self.t = t + dt
        self.steps += 1

    def water(self) -> dict[str, float]:
        """Water held in the sheets, dripping from them, and fed by water tables, kg."""
        return {"absorbed_water": sum(float(s.water.sum()) for s in self.sheets),
                "dripping_water": sum(float(s.drip.sum()) for s in self.sheets),
                "fed_water": sum(s.supplied for s in self.sheets)}

    def mass(self) -> float:
        """The water the sheets hold and drip, kg (the cloth's dry mass is the cloth's)."""
        return sum(s.total_water() for s in self.sheets)

    def count(self) -> int:
        return sum(s.n for s in self.sheets)

    def frame_arrays(self) -> dict[str, NDArray[Any]]:
        """Nodes, their saturation and water (kg), and the sheet each belongs to."""
        sheets = self.sheets
        return {"position": np.concatenate([s.position for s in sheets]),
                "saturation": np.concatenate([s.saturation for s in sheets]),
                "water": np.concatenate([s.water for s in sheets]),
                "sheet": np.concatenate([np.full(s.n, k) for k, s in enumerate(sheets)])}

    def state_dict(self) -> dict[str, Any]:
        return {"time": self.t, "steps": self.steps,
                "sheets": {str(k): s.get_state() for k, s in enumerate(self.sheets)}}

    def load_state_dict(self, state: dict[str, Any]) -> None:
        self.t, self.steps = float(state["time"]), int(state.get("steps", 0))
        for k, sheet in enumerate(self.sheets):
            sheet.set_state(state["sheets"][str(k)])
