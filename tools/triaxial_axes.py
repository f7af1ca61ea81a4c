"""The three panels the triaxial plots share (tools/lammps_triaxial_plot.py,
tools/studies_plot.py): deviator stress, volumetric strain and broken bond
fraction against axial strain."""

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def triaxial_axes(figsize):
    """A figure and its three axes, side by side."""
    return plt.subplots(1, 3, figsize=figsize)


def mean_and_spread(ax, strain, values, colour, label):
    """The mean over the seeds of `values` (one row per seed) and, shaded, their min-max."""
    ax.plot(strain, values.mean(axis=0), color=colour, label=label)
    ax.fill_between(strain, values.min(axis=0), values.max(axis=0), color=colour, alpha=0.15, lw=0)


def finish(fig, axes, picture, legend_size):
    """Labels, grid and the legend of the first panel; writes PICTURE."""
    axes[0].set_ylabel("deviator stress q (kPa)")
    axes[1].set_ylabel("volumetric strain (%, compression positive)")
    axes[2].set_ylabel("broken bond fraction")
    for ax in axes:
        ax.set_xlabel("axial strain (%)")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=legend_size)
    fig.tight_layout()
    fig.savefig(picture, dpi=110)
