#!/usr/bin/env python3
"""Pictures of a cemented sample from the reference integrator's VTK
snapshots (cemented_triaxial --snapshots): the clusters of spheres joined
by intact bonds (Fig. 11), and the intact bonds coloured by how close they
are to breaking (fs2 + fr2 + ft2 of Eq. 13, 1 at breakage).

    tools/bond_pictures.py DIR PREFIX_CLUSTERS PREFIX_BONDS OUT_DIR
    e.g. tools/bond_pictures.py run triaxial_1pct_at_7pct triaxial_1pct_at_1pct docs/figures
Reads DIR/<prefix>_spheres.vtp and _bonds.vtp (Debian's python3-vtk9),
draws with matplotlib; writes OUT_DIR/bond_clusters.png and bond_states.png.
"""

import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import vtk  # noqa: E402
from bond_drawing import draw_bonds  # noqa: E402  (tools/bond_drawing.py)
from vtk.util.numpy_support import vtk_to_numpy  # noqa: E402


def read(path):
    reader = vtk.vtkXMLPolyDataReader()
    reader.SetFileName(path)
    reader.Update()
    if reader.GetErrorCode() != 0:
        sys.exit(f"cannot read {path}")
    return reader.GetOutput()


if len(sys.argv) != 5:
    sys.exit(__doc__)
directory, cluster_prefix, bond_prefix, out = sys.argv[1:]
os.makedirs(out, exist_ok=True)

# Clusters: each sphere a dot sized by its radius, coloured by its cluster (the largest ones distinct).
spheres = read(os.path.join(directory, cluster_prefix + "_spheres.vtp"))
x = vtk_to_numpy(spheres.GetPoints().GetData()) * 1e3
radius = vtk_to_numpy(spheres.GetPointData().GetArray("radius")) * 1e3
cluster = vtk_to_numpy(spheres.GetPointData().GetArray("cluster"))
sizes = np.bincount(cluster)
figure = plt.figure(figsize=(10, 5))
ax = figure.add_subplot(1, 2, 1, projection="3d")
palette = plt.get_cmap("tab10")
colors = np.array([palette(c % 10) if c < 10 else (0.75, 0.75, 0.75, 1.0) for c in cluster])
ax.scatter(x[:, 0], x[:, 1], x[:, 2], s=(radius / radius.max()) ** 2 * 60, c=colors, depthshade=True)
ax.set_box_aspect(np.ptp(x, axis=0))
ax.set_xlabel("x [mm]")
ax.set_ylabel("y [mm]")
ax.set_zlabel("z [mm]")
ax.set_title(f"{cluster_prefix}: {len(sizes)} clusters\n(10 largest in colour, the rest grey)")
hist = figure.add_subplot(1, 2, 2)
values, counts = np.unique(sizes, return_counts=True)
hist.bar(np.arange(len(values)), counts, tick_label=[str(v) for v in values])
hist.set_xlabel("cluster size [spheres]")
hist.set_ylabel("clusters")
hist.set_yscale("log")
hist.set_title("clusters joined by intact bonds (Fig. 11)")
plt.setp(hist.get_xticklabels(), rotation=90, fontsize=7)
figure.tight_layout()
figure.savefig(os.path.join(out, "bond_clusters.png"), dpi=110)

# Bonds: a segment between the centres of each intact bond, coloured by fs2 + fr2 + ft2.
bonds = read(os.path.join(directory, bond_prefix + "_bonds.vtp"))
points = vtk_to_numpy(bonds.GetPoints().GetData()) * 1e3
lines = vtk_to_numpy(bonds.GetLines().GetConnectivityArray()).reshape(-1, 2)
data = bonds.GetCellData()
intact = vtk_to_numpy(data.GetArray("intact")).astype(bool)
total = vtk_to_numpy(data.GetArray("sum"))
figure = plt.figure(figsize=(10, 5))
ax = figure.add_subplot(1, 2, 1, projection="3d")
draw_bonds(figure, ax, points[lines[intact]], total[intact], points, (0, 1), "inferno_r", "fs2 + fr2 + ft2 (1: breaks)",
           width=1.5)
ax.set_title(f"{bond_prefix}: {intact.sum()} intact of {len(intact)} bonds")
hist = figure.add_subplot(1, 2, 2)
hist.hist(total[intact], bins=40, range=(0, 1))
hist.set_xlabel("fs2 + fr2 + ft2 of the intact bonds")
hist.set_ylabel("bonds")
hist.set_title("how close the bonds are to breaking (Eq. 13)")
figure.tight_layout()
figure.savefig(os.path.join(out, "bond_states.png"), dpi=110)
print(f"wrote {out}/bond_clusters.png and {out}/bond_states.png")
