#!/usr/bin/env python3
"""The studies' curves (scripts/studies.sh OUT): for each named test, the
mean over its seeds of the deviator stress, the volumetric strain and the
broken bond fraction against axial strain (the seeds' rows are at the same
steps), one colour per test, and the spread of q (min to max over the seeds)
shaded.

    tools/studies_plot.py OUT PICTURE.png TEST[=LABEL] [TEST[=LABEL] ...]

Each TEST is a directory OUT/TEST/seed<N>/ holding triaxial_1pct.csv (the 1 % test;
triaxial_10.csv in runs made before the files were named by the content's exact text).
"""

import glob
import os
import sys

import numpy as np
from triaxial_axes import finish, mean_and_spread, triaxial_axes  # tools/triaxial_axes.py


def seed_curves(out, test):
    """The 1 % curves of every finished seed of OUT/TEST, cut to the shortest."""
    runs = []
    for seed in sorted(glob.glob(os.path.join(out, test, "seed*"))):
        path = next((p for p in (os.path.join(seed, f) for f in ("triaxial_1pct.csv", "triaxial_10.csv"))
                     if os.path.exists(p)), None)
        if path is None:
            continue
        if os.path.exists(os.path.join(os.path.dirname(path), "done")):
            runs.append(np.genfromtxt(path, delimiter=",", names=True))
    if not runs:
        sys.exit(f"studies_plot: no finished seed of {test} under {out}")
    rows = min(len(r) for r in runs)
    return [r[:rows] for r in runs]


def main(argv):
    if len(argv) < 4:
        sys.exit(__doc__.strip())
    out, picture = argv[1], argv[2]
    fig, axes = triaxial_axes(figsize=(14, 4.2))
    for n, spec in enumerate(argv[3:]):
        test, _, label = spec.partition("=")
        runs = seed_curves(out, test)
        strain = 100 * runs[0]["axial_strain"]
        q = np.array([r["q_kPa"] for r in runs])
        colour = f"C{n}"
        name = f"{label or test} ({len(runs)} seeds)"
        mean_and_spread(axes[0], strain, q, colour, name)
        axes[1].plot(strain, 100 * np.mean([r["volumetric_strain"] for r in runs], axis=0), color=colour)
        axes[2].plot(strain, np.mean([r["broken_bond_fraction"] for r in runs], axis=0), color=colour)
    finish(fig, axes, picture, legend_size=7)


if __name__ == "__main__":
    main(sys.argv)
