#!/usr/bin/env python3
"""Figures and tables of one study of scripts/studies.sh (OUT/STUDY/seed<N>/,
the seeds that are done), every test of it (content, confining stress) as
the mean over the seeds:

    tools/studies_figures.py table OUT STUDY
        a markdown row per test: seeds, peak q, initial stiffness, final q
        (mean and min-max over the seeds), broken fraction and volumetric
        strain at the end, p at the peak, final q/p
    tools/studies_figures.py curves OUT STUDY PICTURE [CONFINING_KPA]
        per content: q, volumetric strain, broken fraction (Fig. 10), and
        the breakage and dilation rates (Figs. 20, 21) against axial strain
    tools/studies_figures.py pressures OUT STUDY PICTURE CONTENT
        q and volumetric strain of one content at each confining stress
        (Fig. 16), and every content's peak states in the p-q plane with
        the least-squares line through them (Fig. 18)
    tools/studies_figures.py envelopes OUT PICTURE STUDY:CONTENT[:LABEL]...
        the peak states in the p-q plane of several series (e.g. the dense
        and loose samples, or bonds with and without defects: Figs. 16b,
        18, 19b), each joined point to point, with its least-squares line
        and the secant slopes between neighbouring pressures (printed too:
        a curved envelope has falling slopes)
    tools/studies_figures.py windows OUT STUDY [WIDTH_PERCENT]
        per test, over windows of axial strain (default 5 % wide): q, q/p
        (p = confining + q/3, the drained triaxial test) and the dilation
        rate, each sample's window mean, then mean +- standard deviation
        over the seeds (the critical state: q and volume constant)
    tools/studies_figures.py breakage OUT STUDY PICTURE
        per content, the fn of the bonds that broke by strain window
        (Fig. 23) and the mean shares fs2, fr2, ft2 of the failure
        criterion at breakage (Fig. 25), from breakage_<tag>.csv or .csv.gz

Labels come from the files (summary.csv: test, content, pressure, e0).
"""

import csv
import glob
import math
import os
import sys

import numpy as np
from triaxial_axes import finish, mean_and_spread  # tools/triaxial_axes.py

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def tests_of(out, study):
    """{(content, confining): [(seed dir, summary row), ...]} of the done seeds, in file order."""
    tests = {}
    for seed_dir in sorted(glob.glob(os.path.join(out, study, "seed*"))):
        if not os.path.exists(os.path.join(seed_dir, "done")):
            continue
        with open(os.path.join(seed_dir, "summary.csv"), newline="") as f:
            for row in csv.DictReader(f):
                key = (float(row["content_percent"]), float(row["confining_kPa"]))
                tests.setdefault(key, []).append((seed_dir, row))
    if not tests:
        sys.exit(f"studies_figures: no finished seed of {study} under {out}")
    return tests


def seed_file(seed_dir, name):
    """SEED_DIR/NAME, or NAME.gz where it was committed gzipped (docs/studies)."""
    path = os.path.join(seed_dir, name)
    return path if os.path.exists(path) else path + ".gz"


def curves_of(runs):
    """The seeds' curves of one test, cut to the shortest (the rows are at the same steps)."""
    curves = [np.genfromtxt(seed_file(d, f"{r['test']}_{r['file_tag']}.csv"), delimiter=",", names=True)
              for d, r in runs]
    rows = min(len(c) for c in curves)
    return [c[:rows] for c in curves]


def spread(values, digits=0):
    """'mean (min-max)', or the one value."""
    v = np.asarray(values, dtype=float)
    f = f"{{:.{digits}f}}"
    if len(v) == 1:
        return f.format(v[0])
    return f"{f.format(v.mean())} ({f.format(v.min())}-{f.format(v.max())})"


def content_name(content):
    return "uncemented" if content == 0 else f"{content:g} %"


def label_of(content, confining, test):
    name = content_name(content)
    return name if test == "unconfined" else f"{name}, {confining:g} kPa"


def table(out, study):
    print("| test | seeds | e0 | peak q (kPa) | initial stiffness (MPa) | final q (kPa) | broken at the end "
          "| volumetric strain at the end | p at the peak (kPa) | final q/p "
          "| strain at the peak / max breakage rate / max dilation rate (mean curves) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for (content, confining), runs in tests_of(out, study).items():
        rows = [r for _, r in runs]
        curves = curves_of(runs)
        end = 100 * np.mean([c["axial_strain"][-1] for c in curves])
        ev = np.mean([c["volumetric_strain"][-1] for c in curves])
        ratio = np.mean([float(r["final_q_over_p"]) for r in rows])
        print(f"| {label_of(content, confining, rows[0]['test'])} to {end:.1f} % | {len(rows)} "
              f"| {np.mean([float(r['void_ratio']) for r in rows]):.3f} "
              f"| {spread([r['peak_q_kPa'] for r in rows])} | {spread([r['initial_stiffness_MPa'] for r in rows])} "
              f"| {spread([r['final_q_kPa'] for r in rows])} "
              f"| {np.mean([c['broken_bond_fraction'][-1] for c in curves]):.2f} "
              f"| {'-' if math.isnan(ev) else f'{100 * ev:.1f} %'} "
              f"| {np.mean([float(r['p_at_peak_kPa']) for r in rows]):.0f} "
              f"| {'-' if math.isnan(ratio) else f'{ratio:.3f}'} | {strains_of_peaks(curves)} |")


def strains_of_peaks(curves):
    """Axial strains (%) of the mean curve's peak q and of its (smoothed) largest breakage and dilation rates."""
    strain = 100 * curves[0]["axial_strain"]
    at = [strain[np.argmax(np.mean([c[name] for c in curves], axis=0) if name == "q_kPa"
                           else smoothed(np.mean([c[name] for c in curves], axis=0)))]
          for name in ("q_kPa", "breakage_rate", "dilation_rate")]
    cemented = np.mean([c["broken_bond_fraction"][-1] for c in curves]) > 0
    ev = np.mean([c["volumetric_strain"][-1] for c in curves])
    return (f"{at[0]:.2f} / {f'{at[1]:.2f}' if cemented else '-'} / "
            f"{'-' if math.isnan(ev) else f'{at[2]:.2f}'} %")


def smoothed(values, rows=7):
    """A running mean over `rows` rows (the rates between rows are noisy)."""
    kernel = np.ones(rows) / rows
    return np.convolve(values, kernel, mode="same")


def title_of(runs, what, how="mean; q shaded min-max"):
    rows = [r for _, r in runs]
    e0 = np.mean([float(r["void_ratio"]) for r in rows])
    seeds = f"{len(rows)} seed" + ("s" if len(rows) > 1 else "")
    return f"{what}: {rows[0]['spheres']} spheres, e0 {e0:.3f}, {seeds} ({how})"


def curves(out, study, picture, confining=None):
    tests = tests_of(out, study)
    if confining is None:
        confining = sorted({p for _, p in tests})[0]
    chosen = [(content, runs) for (content, p), runs in tests.items() if p == confining]
    fig, grid = plt.subplots(2, 3, figsize=(14, 8))
    axes = grid[0]
    for n, (content, runs) in enumerate(sorted(chosen)):
        c = curves_of(runs)
        strain = 100 * c[0]["axial_strain"]
        q = np.array([r["q_kPa"] for r in c])
        colour = f"C{n}"
        label = label_of(content, confining, runs[0][1]["test"])
        mean_and_spread(axes[0], strain, q, colour, label)
        axes[1].plot(strain, 100 * np.mean([r["volumetric_strain"] for r in c], axis=0), color=colour)
        axes[2].plot(strain, np.mean([r["broken_bond_fraction"] for r in c], axis=0), color=colour)
        if content > 0:
            grid[1][0].plot(strain, smoothed(np.mean([r["breakage_rate"] for r in c], axis=0)), color=colour,
                            label=label)
        grid[1][1].plot(strain, smoothed(np.mean([r["dilation_rate"] for r in c], axis=0)), color=colour)
    if runs[0][1]["test"] == "unconfined":  # no wall bounds the sample: no volumetric strain
        for ax in (axes[1], grid[1][1]):
            ax.cla()
            ax.axis("off")
            ax.text(0, 0.5, "unconfined: no volumetric strain\n(no wall bounds the sample)", fontsize=9)
    grid[1][0].set_ylabel("breakage rate d(broken)/d(axial strain)")
    grid[1][1].set_ylabel("dilation rate -d(volumetric)/d(axial strain)")
    for ax in grid[1][:2]:
        if ax.axison:
            ax.set_xlabel("axial strain (%)")
            ax.grid(alpha=0.3)
            ax.set_xscale("symlog", linthresh=1)
    grid[1][2].axis("off")
    grid[1][2].text(0, 0.5, "rates: running mean over 7 rows\n(x axis linear to 1 %, then logarithmic)",
                    fontsize=9)
    fig.suptitle(title_of(chosen[0][1], study))
    finish(fig, axes, picture, legend_size=8)


def pressures(out, study, picture, content):
    tests = tests_of(out, study)
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.4))
    levels = sorted({p for c, p in tests if c == content})
    for n, p in enumerate(levels):
        c = curves_of(tests[(content, p)])
        strain = 100 * c[0]["axial_strain"]
        q = np.array([r["q_kPa"] for r in c])
        mean_and_spread(axes[0], strain, q, f"C{n}", f"{p:g} kPa")
        axes[1].plot(strain, 100 * np.mean([r["volumetric_strain"] for r in c], axis=0), color=f"C{n}")
    axes[0].set_title(f"{content:g} % at each confining stress (Fig. 16)")
    axes[0].set_ylabel("deviator stress q (kPa)")
    axes[1].set_ylabel("volumetric strain (%, compression positive)")
    for n, c in enumerate(sorted({c for c, _ in tests})):
        p, q = peak_points(tests, c)
        slope, intercept = np.polyfit(p, q, 1)
        axes[2].plot(p, q, "o", color=f"C{n}")
        line = np.linspace(0, p.max() * 1.05, 2)
        axes[2].plot(line, intercept + slope * line, color=f"C{n}",
                     label=f"{content_name(c)}: q = {intercept:.0f} kPa + {slope:.2f} p")
    axes[2].set_xlabel("mean stress p at the peak (kPa)")
    axes[2].set_ylabel("peak deviator stress q (kPa)")
    axes[2].set_title("peak states (Fig. 18)")
    axes[2].legend(fontsize=8)
    for ax in axes:
        ax.grid(alpha=0.3)
    for ax in axes[:2]:
        ax.set_xlabel("axial strain (%)")
    axes[0].legend(fontsize=8)
    fig.suptitle(title_of(tests[(content, levels[0])], study))
    fig.tight_layout()
    fig.savefig(picture, dpi=110)


def peak_points(tests, content):
    """(p, q) at the peaks of one content, mean over the seeds, by confining stress."""
    points = sorted((np.mean([float(r["p_at_peak_kPa"]) for _, r in runs]),
                     np.mean([float(r["peak_q_kPa"]) for _, r in runs])) for (c, _), runs in tests.items()
                    if c == content)
    if not points:
        sys.exit(f"studies_figures: no test with {content:g} % bond content")
    return np.array(points).T


def envelopes(out, picture, series):
    fig, axis = plt.subplots(figsize=(7, 5))
    top = 0
    for n, item in enumerate(series):
        parts = item.split(":")
        if len(parts) not in (2, 3):
            sys.exit(f"studies_figures: '{item}' is not STUDY:CONTENT[:LABEL]")
        study, content = parts[0], float(parts[1])
        tests = tests_of(out, study)
        p, q = peak_points(tests, content)
        seeds = min(len(runs) for (c, _), runs in tests.items() if c == content)
        e0 = np.mean([float(r["void_ratio"]) for (c, _), runs in tests.items() if c == content for _, r in runs])
        label = parts[2] if len(parts) == 3 else f"{study}, {content:g} %"
        slope, intercept = np.polyfit(p, q, 1)
        secants = np.diff(q) / np.diff(p)
        print(f"{label}: e0 {e0:.3f}, {seeds} seed(s); peaks (p, q) kPa "
              + ", ".join(f"({a:.0f}, {b:.0f})" for a, b in zip(p, q))
              + f"; line q = {intercept:.0f} + {slope:.3f} p; secant slopes " + ", ".join(f"{m:.3f}" for m in secants))
        axis.plot(p, q, "o-", color=f"C{n}", label=f"{label} (e0 {e0:.2f}): q = {intercept:.0f} kPa + {slope:.2f} p")
        line = np.linspace(0, p.max() * 1.05, 2)
        axis.plot(line, intercept + slope * line, ":", color=f"C{n}")
        top = max(top, p.max())
    axis.set_xlim(0, top * 1.1)
    axis.set_ylim(bottom=0)
    axis.set_xlabel("mean stress p at the peak (kPa)")
    axis.set_ylabel("peak deviator stress q (kPa)")
    axis.set_title("peak states: points joined, least-squares lines dotted")
    axis.grid(alpha=0.3)
    axis.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(picture, dpi=110)


def windows(out, study, width):
    print("| test | seeds | axial strain | q (kPa) | q/p | dilation rate -d(volumetric)/d(axial) |")
    print("|---|---|---|---|---|---|")
    for (content, confining), runs in tests_of(out, study).items():
        label = label_of(content, confining, runs[0][1]["test"])
        curves = curves_of(runs)
        strain = 100 * curves[0]["axial_strain"]
        for lo in np.arange(0, strain[-1] - width + 1e-9, width):
            inside = (strain >= lo) & (strain <= lo + width)
            first, last = np.flatnonzero(inside)[[0, -1]]
            per_seed = np.array([(c["q_kPa"][inside].mean(),
                                  np.mean(c["q_kPa"][inside] / (confining + c["q_kPa"][inside] / 3)),
                                  -(c["volumetric_strain"][last] - c["volumetric_strain"][first])
                                  / (c["axial_strain"][last] - c["axial_strain"][first])) for c in curves])
            sd = per_seed.std(axis=0, ddof=1) if len(curves) > 1 else np.zeros(3)
            m = per_seed.mean(axis=0)
            print(f"| {label} | {len(curves)} | {lo:g}-{lo + width:g} % | {m[0]:.1f} +- {sd[0]:.1f} "
                  f"| {m[1]:.3f} +- {sd[1]:.3f} | {m[2]:.3f} +- {sd[2]:.3f} |")


def breakage(out, study, picture):
    tests = tests_of(out, study)
    strain_windows = [(0, 1), (1, 5), (5, 15), (15, 100)]
    cemented = sorted(k for k in tests if k[0] > 0)
    fig, axes = plt.subplots(2, len(cemented), figsize=(4 * len(cemented), 7.5), squeeze=False)
    bins = np.linspace(0, 0.5, 41)  # fn above 0.5: counted in the legend, not drawn
    for col, key in enumerate(cemented):
        events = []
        for d, r in tests[key]:
            data = np.genfromtxt(seed_file(d, f"breakage_{r['file_tag']}.csv"), delimiter=",", names=True)
            events.append(np.atleast_1d(data))
        e = np.concatenate(events)
        strain = 100 * e["axial_strain"]
        shares = []
        for n, (lo, hi) in enumerate(strain_windows):
            inside = (strain >= lo) & (strain < hi)
            if inside.sum() == 0:
                continue
            axes[0][col].hist(e["fn"][inside], bins=bins, histtype="step", color=f"C{n}", density=True,
                              label=f"{lo}-{min(hi, strain.max()):.0f} %: {inside.sum()} bonds")
            total = e["fs2"][inside] + e["fr2"][inside] + e["ft2"][inside]
            ok = total > 0
            shares.append((f"{lo}-{min(hi, strain.max()):.0f} %",
                           [np.mean(e[name][inside][ok] / total[ok]) for name in ("fs2", "fr2", "ft2")]))
        name = label_of(key[0], key[1], tests[key][0][1]["test"])
        axes[0][col].set_title(f"{name}: fn at breakage (Fig. 23)")
        axes[0][col].set_xlabel("fn")
        axes[0][col].legend(fontsize=7)
        labels = [s[0] for s in shares]
        bottom = np.zeros(len(shares))
        for n, part in enumerate(("fs2 (shear)", "fr2 (rolling)", "ft2 (twisting)")):
            values = np.array([s[1][n] for s in shares])
            axes[1][col].bar(labels, values, bottom=bottom, label=part, color=f"C{n + 4}")
            bottom += values
        axes[1][col].set_title("mean shares of fs2 + fr2 + ft2 (Fig. 25)")
        axes[1][col].set_xlabel("axial strain window")
        axes[1][col].legend(fontsize=7)
    fig.suptitle(title_of(tests[cemented[0]], study, "the seeds' breakages pooled"))
    fig.tight_layout()
    fig.savefig(picture, dpi=110)


def main(argv):
    if len(argv) < 4 or argv[1] not in ("table", "curves", "pressures", "envelopes", "windows", "breakage"):
        sys.exit(__doc__.strip())
    what, out = argv[1:3]
    if what == "envelopes":
        if len(argv) < 5:
            sys.exit(__doc__.strip())
        envelopes(out, argv[3], argv[4:])
        return
    study = argv[3]
    if what == "table":
        table(out, study)
    elif what == "windows":
        windows(out, study, float(argv[4]) if len(argv) > 4 else 5.0)
    elif what == "curves":
        curves(out, study, argv[4], float(argv[5]) if len(argv) > 5 else None)
    elif what == "pressures":
        pressures(out, study, argv[4], float(argv[5]))
    else:
        breakage(out, study, argv[4])


if __name__ == "__main__":
    main(sys.argv)
