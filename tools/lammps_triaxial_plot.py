#!/usr/bin/env python3
"""The triaxial test in LAMMPS (in.cemented_triaxial's OUT/triaxial.txt)
against the reference integrator (cemented_triaxial's triaxial_<content>.csv)
on the same packing: deviator stress, volumetric strain and broken bond
fraction against axial strain, one colour per test, the reference dashed.

    tools/lammps_triaxial_plot.py PICTURE.png REFERENCE_CSV LAMMPS_TXT LABEL [REFERENCE_CSV LAMMPS_TXT LABEL ...]

REFERENCE_CSV "-": the LAMMPS curve alone.
"""

import sys

import numpy as np
from triaxial_axes import finish, triaxial_axes  # tools/triaxial_axes.py


def reference_curve(path):
    """axial strain, q [kPa], volumetric strain, broken fraction from cemented_triaxial's CSV."""
    data = np.genfromtxt(path, delimiter=",", names=True)
    return data["axial_strain"], data["q_kPa"], data["volumetric_strain"], data["broken_bond_fraction"]


def lammps_curve(path):
    """The same from the deck's triaxial.txt (step axial_strain q_kPa p_kPa volumetric_strain broken_bond_fraction ...)."""
    data = np.loadtxt(path, comments="#", ndmin=2)
    return data[:, 1], data[:, 2], data[:, 4], data[:, 5]


def main(argv):
    if len(argv) < 5 or (len(argv) - 2) % 3:
        sys.exit(__doc__.strip())
    picture, tests = argv[1], argv[2:]
    fig, axes = triaxial_axes(figsize=(13, 4))
    for n in range(0, len(tests), 3):
        reference, lammps, label = tests[n:n + 3]
        colour = f"C{n // 3}"
        curves = [(lammps_curve(lammps), "-", "LAMMPS")]
        if reference != "-":
            curves.insert(0, (reference_curve(reference), "--", "reference"))
        for curve, style, source in curves:
            strain, q, volumetric, broken = curve
            axes[0].plot(100 * strain, q, style, color=colour, label=f"{label}, {source}")
            axes[1].plot(100 * strain, 100 * volumetric, style, color=colour)
            axes[2].plot(100 * strain, broken, style, color=colour)
    finish(fig, axes, picture, legend_size=8)


if __name__ == "__main__":
    main(sys.argv)
