"""The world of coupled models: models, couplings, the step sequence, the frame schedule."""

from motes.world.coupling import Coupling
from motes.world.model import Model
from motes.world.world import Observer, World, WorldError

__all__ = ["Coupling", "Model", "Observer", "World", "WorldError"]
