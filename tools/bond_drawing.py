"""Shared by the picture scripts: bonds as coloured segments in a 3D axes."""

import numpy as np
from mpl_toolkits.mplot3d.art3d import Line3DCollection


def draw_bonds(figure, ax, segments, values, points, limits, cmap, label, width=1.0):
    """Segments (n, 2, 3) coloured by values within limits, the axes fitted
    to points (m, 3) in mm at their true aspect, a colour bar with label."""
    collection = Line3DCollection(segments, cmap=cmap, linewidths=width)
    collection.set_array(values)
    collection.set_clim(*limits)
    ax.add_collection3d(collection)
    ax.set_xlim(points[:, 0].min(), points[:, 0].max())
    ax.set_ylim(points[:, 1].min(), points[:, 1].max())
    ax.set_zlim(points[:, 2].min(), points[:, 2].max())
    ax.set_box_aspect(np.ptp(points, axis=0))
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm]")
    ax.set_zlabel("z [mm]")
    figure.colorbar(collection, ax=ax, shrink=0.6, label=label)
