"""Cost per steady-state point of the virtual test rig (the baseline for a faster steady-state solver).

Times the rig on a fixed set of Fig. 8 points for the fluid and the approximate model, and, in the
same run, the same rig on the fluid model with a fixed decoupler at a tiny amplitude (a linear
problem for the same integrator: the reference). Prints seconds per point and the ratios to the
reference, which are what to compare between runs or machines. Usage: python tools/benchmark_rig.py
"""

import time
from pathlib import Path

from hydromount.analysis.rig import run_rig
from hydromount.params import load_mount
from hydromount.studies.nonlinear_mounts import rig_model

PARAMS = Path(__file__).resolve().parents[1] / "params"
POINTS = [(2.0, 0.5e-3), (5.0, 1e-3), (10.0, 2e-3), (15.0, 3e-3), (30.0, 1e-3), (45.0, 2e-3)]


def seconds_per_point(model_for, points) -> float:
    start = time.perf_counter()
    for freq_hz, amplitude in points:
        run_rig(model_for(amplitude), freq_hz, amplitude)
    return (time.perf_counter() - start) / len(points)


def main() -> None:
    fluid = load_mount(PARAMS / "mount_D_fluid.yaml")
    approximate = load_mount(PARAMS / "mount_D_approximate.yaml")
    fixed = fluid.model_copy(update={"decoupler": "fixed"})
    reference = seconds_per_point(lambda a: rig_model(fixed, a), [(f, 1e-9) for f, _ in POINTS])
    results = {
        "fluid (free decoupler)": seconds_per_point(lambda a: rig_model(fluid, a), POINTS),
        "approximate": seconds_per_point(lambda a: rig_model(approximate, a), POINTS),
    }
    print(f"reference (fluid, fixed decoupler, linear): {reference:.3f} s per steady-state point")
    for name, cost in results.items():
        print(f"{name}: {cost:.3f} s per steady-state point, {cost / reference:.2f} x the reference")


if __name__ == "__main__":
    main()
