"""Fluid surfaces: the mesh of particles at rest encloses their volume.

N particles on a lattice of spacing s fill N s³ of space; a surface reconstructed from
them is closed and manifold (every edge in exactly two triangles, once each way, Euler
characteristic 2) and encloses that volume. The band is the ±3 % of the fluid-surface
issue (REFERENCES §9: splashsurf's own tests hold a resting block to a few per cent). The
volume comes from the divergence theorem over the triangles, not from the particles.
"""

from __future__ import annotations

from typing import ClassVar

from motes.lab.validation.case import Figure, Outcome, Series, ValidationCase, relative_error

__all__ = ["SurfaceVolume"]


class SurfaceVolume(ValidationCase):
    name = "surface-volume"
    title = "A resting pool's surface mesh encloses its particles' volume"
    reference = "N s³, the volume N lattice particles of spacing s fill"
    source = "geometry (the divergence theorem over the mesh's triangles)"
    band: ClassVar[float] = 0.03

    def run(self, quick: bool) -> Outcome:
        from motes.sph import fluid_block
        from motes.surface import KERNELS, SurfaceSettings, reconstruct

        # One size for the quick suite too: it costs under a second, and a block of a few
        # hundred particles loses more than 3 % to its rounded edges (300: −5.7 % isotropic).
        spacing = 0.02
        upper = [0.4, 0.2, 0.3]
        block = fluid_block([0.0, 0.0, 0.0], upper, spacing)
        expected = len(block) * spacing**3
        errors, rows = {}, []
        for kernel in KERNELS:
            mesh = reconstruct(block, spacing, SurfaceSettings(kernel=kernel))
            report = mesh.edge_report()
            closed = report["boundary"] == 0 and report["non_manifold"] == 0 \
                and report["euler"] == 2
            errors[kernel] = relative_error(mesh.volume(), expected) if closed else float("inf")
            rows.append((f"{kernel}: volume / (N s³) − 1, closed and manifold",
                         f"{errors[kernel]:+.2%}, {closed}"))
        worst = max(errors.values(), key=abs)
        return Outcome(
            measured=worst, expected=0.0, tolerance=f"±{self.band:.0%}",
            passed=all(abs(e) <= self.band for e in errors.values()),
            summary=f"{len(block):,} particles, {' × '.join(f'{u:g}' for u in upper)} m, "
                    f"s = 2 cm; worst of the two kernels",
            figure=Figure("kernel (0 anisotropic, 1 isotropic)", "volume / (N s³) − 1", [
                Series.of("motes", [0, 1], [errors[k] for k in KERNELS], "points"),
                Series.of("+3 %", [0, 1], [self.band, self.band], "dashed"),
                Series.of("−3 %", [0, 1], [-self.band, -self.band], "dashed")]),
            rows=rows)
