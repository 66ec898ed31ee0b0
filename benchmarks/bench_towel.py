"""The ``towel`` scene: wall seconds per simulated second, and where they go.

Builds the built-in ``towel`` (a porous cloth of 345 nodes with its foot in a pool of
~13,000 DFSPH particles), runs one frame to compile, then ``--seconds`` simulated seconds
from there, timing every model's step and every coupling's phases. Shares: the cloth's
solve (its backward-Euler model), the fluid (the SPH model), the wetting (the water in
the cloth: its transport model, soaking and dripping, the wet nodes' mass) and the rest
(the fluid's forces on the cloth, the solids' samples handed to the fluid), beside the
frame writing that ``motes run`` adds. Usage::

    python benchmarks/bench_towel.py [--seconds 1.0] [--start 0.0]
"""

from __future__ import annotations

import argparse
import time
from collections import defaultdict
from collections.abc import Callable
from typing import Any

from motes.coupling import ClothFluid, ClothWetting, WetCloth
from motes.porous import PorousSheetModel
from motes.scene import load_scene
from motes.scene.build import build_scene
from motes.sph import FluidModel


def _timed(spent: dict[str, float], key: str, call: Callable[..., Any]) -> Callable[..., Any]:
    def run(*args: Any, **kwargs: Any) -> Any:
        start = time.perf_counter()
        try:
            return call(*args, **kwargs)
        finally:
            spent[key] += time.perf_counter() - start
    return run


def _share(thing: object) -> str:
    if isinstance(thing, FluidModel):
        return "fluid"
    if isinstance(thing, PorousSheetModel | ClothWetting | WetCloth):
        return "wetting"
    if isinstance(thing, ClothFluid):
        return "cloth-fluid forces"
    if getattr(thing, "name", "") == "cloth":
        return "cloth solve"
    return "other couplings"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=1.0)
    parser.add_argument("--start", type=float, default=0.0,
                        help="simulated seconds to run untimed first (after a compile frame)")
    args = parser.parse_args()
    built = build_scene(load_scene("towel").scene)
    world = built.world
    world.run(frames=1)  # compile
    if args.start > 0:
        world.run(duration=args.start)
    spent: dict[str, float] = defaultdict(float)
    for model in world.models.values():
        model.step = _timed(spent, _share(model), model.step)  # type: ignore[method-assign]
    for coupling in world.couplings:
        for phase in ("publish", "after", "exchange"):
            setattr(coupling, phase, _timed(spent, _share(coupling), getattr(coupling, phase)))
    t0, steps0, start = world.t, world.coupled_steps, time.perf_counter()
    world.run(duration=args.seconds)
    wall = time.perf_counter() - start
    simulated = world.t - t0
    fluid = next(m for m in world.models.values() if isinstance(m, FluidModel))
    cloth = world.model("cloth")
    print(f"towel: {fluid.count()} fluid particles, {cloth.count()} cloth nodes; "
          f"{world.coupled_steps - steps0} steps over {simulated:.3f} s from t = {t0:.3f} s")
    print(f"wall {wall:.2f} s: {wall / simulated:.2f} wall s per simulated s")
    rest = wall - sum(spent.values())
    for key, seconds in [*sorted(spent.items(), key=lambda kv: -kv[1]),
                         ("frames and diagnostics", rest)]:
        print(f"  {key:>24}: {seconds:7.2f} s  {100 * seconds / wall:5.1f} %")


if __name__ == "__main__":
    main()
