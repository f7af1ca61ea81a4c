#!/usr/bin/env python3
"""A picture of a LAMMPS bondlaw run: the intact bonds between sphere
centres, coloured by their normalized normal force fn (0: the tension
limit, where a pulled bond breaks; ~0.05 unloaded), and the distribution of
fn and of fs2 + fr2 + ft2 (Eq. 13), from the dumps of in.cemented_sample or
in.cemented_triaxial (-var dump_every N):
OUT/spheres.STEP.txt (dump custom: id type radius x y z ...) and
OUT/bond_states.STEP.txt (dump local of compute bondlaw/local: atom1 atom2
kind fn fs2 fr2 ft2 sum energy).

    tools/lammps_bond_picture.py OUT STEP PICTURE.png
"""

import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from bond_drawing import draw_bonds  # noqa: E402  (tools/bond_drawing.py)


def dump_rows(path):
    """The rows after the ITEM: ATOMS / ITEM: ENTRIES line of a LAMMPS text dump, and its column names."""
    with open(path) as f:
        lines = f.read().splitlines()
    for k, line in enumerate(lines):
        if line.startswith("ITEM: ATOMS") or line.startswith("ITEM: ENTRIES"):
            names = line.split()[2:]
            return names, np.array([[float(v) for v in row.split()] for row in lines[k + 1:] if row.strip()])
    sys.exit(f"{path}: no ITEM: ATOMS or ITEM: ENTRIES section")


if len(sys.argv) != 4:
    sys.exit(__doc__)
out, step, picture = sys.argv[1:]
names, spheres = dump_rows(f"{out}/spheres.{step}.txt")
column = {name: k for k, name in enumerate(names)}
position = {int(row[column["id"]]): row[[column["x"], column["y"], column["z"]]] * 1e3 for row in spheres}
_, bonds = dump_rows(f"{out}/bond_states.{step}.txt")
intact = bonds[:, 2] != 0
segments = np.array([[position[int(a)], position[int(b)]] for a, b in bonds[intact][:, :2]])
fn = bonds[intact][:, 3]
closeness = bonds[intact][:, 7]

figure = plt.figure(figsize=(11, 5))
ax = figure.add_subplot(1, 2, 1, projection="3d")
draw_bonds(figure, ax, segments, fn, np.array(list(position.values())), (0, 0.1), "inferno", "fn (0: the tension limit)")
ax.set_title(f"step {step}: {len(position)} spheres,\n{int(intact.sum())} intact bonds")
hist = figure.add_subplot(1, 2, 2)
upper = min(1.0, max(0.2, fn.max(initial=0), closeness.max(initial=0)))  # the values' range, within [0.2, 1]
hist.hist(fn, bins=40, range=(0, upper), alpha=0.7, label="fn")
hist.hist(closeness, bins=40, range=(0, upper), alpha=0.7, label="fs2 + fr2 + ft2 (1: breaks)")
hist.set_yscale("log")
hist.set_xlabel("value for each intact bond")
hist.set_ylabel("bonds")
hist.legend()
hist.set_title("bond_style bondlaw, compute bondlaw/local")
figure.tight_layout()
figure.savefig(picture, dpi=110)
print(f"wrote {picture}")
