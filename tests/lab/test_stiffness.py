"""motes lab stiffness: explicit methods need tiny steps on stiff cloth, backward Euler does not."""

from motes.lab.stiffness import run_stiffness


def test_step_size_limits_on_stiff_cloth():
    study = run_stiffness(stiffness=1e4, counts=5, duration=0.1,
                          steps=(1 / 60, 1 / 480, 1 / 7680))
    implicit = study.methods["backward_euler"]
    assert implicit.largest_stable == 1 / 60
    for name in ("rk4", "verlet"):
        explicit = study.methods[name]
        assert not explicit.runs[0]["stable"]  # 1/60 s blows up
        assert explicit.largest_stable == 1 / 7680
    assert study.to_json()["methods"]["rk4"]["largest_stable_dt"] == 1 / 7680
