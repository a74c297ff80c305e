"""Calibrate the fluid model of mount D so that the quasi-linear estimate from its virtual
measurement at X = 2 mm p-p gives back the paper's mount D parameters (paper_notes.md, A11).

Five physical parameters are each tied to the effective one they mostly set (Table 5):
C_1 -> k_1, R_i1 -> b_ie, I_i -> m_ie, k_r -> k_r, b_r -> b_r; a multiplicative fixed-point
iteration updates them from the misfit of the estimate. Prints the values to put in
the mount file (default params/mount_D_fluid.yaml). Usage:
python tools/calibrate_fluid_mount.py [iterations] [mount file]
"""

import sys

import numpy as np

from hydromount.params import load_mount
from hydromount.studies.nonlinear_mounts import estimate_table, stiffness_sweep

TARGET = {"k_r": 379e3, "b_r": 142.0, "k_1": 344e3, "b_ie": 2300.0, "m_ie": 37.6}
FREQ_HZ = np.linspace(1.0, 50.0, 15)
K_1_GAIN = 2.0
"""C_1 is divided by the k_1 misfit to this power: the estimate's k_1 follows C_1 less than in
proportion where the vacuum stage and the cavitation bound cap the top chamber's pressure swing."""


def main(iterations: int, mount_file: str = "params/mount_D_fluid.yaml") -> None:
    spec = load_mount(mount_file)
    for iteration in range(iterations):
        fit = estimate_table(stiffness_sweep(spec, FREQ_HZ, [2e-3], "fluid")).iloc[0]
        ratio = {name: TARGET[name] / fit[name] for name in TARGET}
        print(iteration, {name: round(float(fit[name]), 3) for name in TARGET}, flush=True)
        spec = spec.model_copy(
            update={
                "top_compliance": spec.top_compliance / ratio["k_1"] ** K_1_GAIN,
                "track_turbulent_resistance": spec.track_turbulent_resistance * ratio["b_ie"] ** 1.5,
                "track_inertance": spec.track_inertance * ratio["m_ie"],
                "k_r": spec.k_r * ratio["k_r"],
                "b_r": spec.b_r * ratio["b_r"],
            }
        )
        print(
            "   ",
            {
                k: f"{getattr(spec, k):.4g}"
                for k in ("top_compliance", "track_turbulent_resistance", "track_inertance", "k_r", "b_r")
            },
            flush=True,
        )


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 6, *sys.argv[2:3])
