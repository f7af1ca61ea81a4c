#!/usr/bin/env python3
"""Calibrates the bond tensile strength sigma_t so that a small cemented
sample's unconfined compressive strength hits a target: the reference
integrator's unconfined compression test (Fig. 17; examples/cemented_triaxial
--test unconfined), 200 spheres, 1 % bond content, run from Python; sigma_t
found by bondlaw.calibrate; every run plotted.

    PYTHONPATH=build/python python3 python/examples/calibrate_sigma_t.py [--target 300] [--out DIR]
"""

import argparse
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import bondlaw  # noqa: E402

parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
parser.add_argument("--target", type=float, default=300.0, help="unconfined strength to reach [kPa] (default 300)")
parser.add_argument("--spheres", type=int, default=200, help="sample size (default 200)")
parser.add_argument("--out", default="calibration-output", help="directory for the plot and the runs' table")
options = parser.parse_args()
os.makedirs(options.out, exist_ok=True)

test = dict(spheres=options.spheres, contents=[1], shear_steps=20000, strain=0.05)
curves = {}


def unconfined_strength(sigma_t):
    result = bondlaw.examples.unconfined(sigma_t=sigma_t, progress=True, **test)
    curves[sigma_t] = result[1.0]["curve"]
    strength = result[1.0]["peak_q_kPa"]
    print(f"sigma_t = {sigma_t / 1e6:8.4f} MPa: unconfined strength {strength:8.2f} kPa")
    return strength


result = bondlaw.calibrate(unconfined_strength, options.target, 1e6, 2e7, tolerance=0.01, budget=8)
print(result)

with open(os.path.join(options.out, "calibration_runs.csv"), "w") as table:
    table.write("run,sigma_t_Pa,unconfined_strength_kPa\n")
    for n, (x, y) in enumerate(result.runs, 1):
        table.write(f"{n},{x:.6g},{y:.6g}\n")

figure, (left, right) = plt.subplots(1, 2, figsize=(11, 4.2))
for n, (x, y) in enumerate(result.runs, 1):
    curve = curves[x]
    right.plot(100 * curve["axial_strain"], curve["q_kPa"], label=f"run {n}: sigma_t = {x / 1e6:.3g} MPa")
    left.plot(x / 1e6, y, "o", color=right.lines[-1].get_color())
    left.annotate(str(n), (x / 1e6, y), textcoords="offset points", xytext=(5, 5))
left.axhline(options.target, color="gray", ls="--", label=f"target {options.target:g} kPa")
left.set_xscale("log")
left.set_xlabel("sigma_t [MPa]")
left.set_ylabel("unconfined compressive strength [kPa]")
left.set_title(f"bondlaw.calibrate: {len(result.runs)} runs, {'converged' if result.converged else 'not converged'}")
left.legend()
right.axhline(options.target, color="gray", ls="--")
right.set_xlabel("axial strain [%]")
right.set_ylabel("axial stress [kPa]")
right.set_title(f"unconfined compression: {options.spheres} spheres, 1 % content")
right.legend(fontsize=8)
figure.tight_layout()
figure.savefig(os.path.join(options.out, "python_calibration.png"), dpi=110)
print(f"wrote {options.out}/python_calibration.png and calibration_runs.csv")
