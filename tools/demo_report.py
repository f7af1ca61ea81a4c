#!/usr/bin/env python3
"""The demo's numbers, from committed runs (standard library only).

    tools/demo_report.py ranges [RUNS] [--check]   RUNS/ranges.csv from RUNS/seed<N>/summary.csv (or checked)
    tools/demo_report.py check RUN [RANGES] [--strict] [--widen=F]   a run's table against the seeds' ranges
    tools/demo_report.py docs [RUNS] [--check]     the docs' demo blocks, written (or checked)

RUNS is docs/demo (scripts/demo_seeds.sh writes it: the demo's configuration
on seeds 1-8); RANGES its ranges.csv. `check` prints, per test and quantity,
the run's value, the seeds' range (min-max) and whether the run is inside
it; with --strict it exits 1 when one is not; --widen=F widens each range
by F times its width on either side (F = 0.25 for another compiler, whose
rounding moves the run along another path: ctest demo_in_range). `docs`
writes the block
between each file's `<!-- demo:NAME -->` and `<!-- /demo:NAME -->` lines
(README.md, docs/validation.md) from the committed runs; --check exits 1
where a file's block differs (ctest demo_docs_current).
"""

import csv
import glob
import io
import gzip
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
RUNS = os.path.join(ROOT, "docs", "demo")

# The quantities of a test the demo reports, as summary.csv names them, with
# their label and the format the tables give them in.
QUANTITIES = [
    ("void_ratio", "void ratio e0", "{:.3f}"),
    ("bonds", "bonds", "{:.0f}"),
    ("peak_q_kPa", "peak q [kPa]", "{:.1f}"),
    ("initial_stiffness_MPa", "initial stiffness [MPa]", "{:.1f}"),
    ("final_q_kPa", "final q [kPa]", "{:.1f}"),
    ("energy_relative_residual", "energy residual / boundary work", "{:.1e}"),
]


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def seed_dirs(runs):
    found = sorted(glob.glob(os.path.join(runs, "seed*")), key=lambda d: int(d.rsplit("seed", 1)[1]))
    if not found:
        sys.exit(f"demo_report: no seed<N>/ under {runs} (scripts/demo_seeds.sh makes them)")
    return found


def seed_summaries(runs):
    """{seed: rows} of every finished seed (its summary.csv written last)."""
    out = {}
    for d in seed_dirs(runs):
        path = os.path.join(d, "summary.csv")
        if os.path.exists(path):
            out[int(d.rsplit("seed", 1)[1])] = read_rows(path)
    return out


def content_label(content):
    return "uncemented" if float(content) == 0 else f"{content} %"


def ranges(runs):
    """[(content, quantity, min, max)] over the seeds, in test order."""
    summaries = seed_summaries(runs)
    first = next(iter(summaries.values()))
    out = []
    for k, row in enumerate(first):
        for name, _, _ in QUANTITIES:
            values = [float(rows[k][name]) for rows in summaries.values()]
            out.append((row["content_percent"], name, min(values), max(values)))
    return sorted(summaries), out


def ranges_text(runs):
    seeds, rows = ranges(runs)
    out = io.StringIO()
    w = csv.writer(out, lineterminator="\n")
    w.writerow(["content_percent", "quantity", "min", "max", "seeds"])
    for content, name, low, high in rows:
        w.writerow([content, name, repr(low), repr(high), f"{seeds[0]}-{seeds[-1]}" if len(seeds) > 1 else seeds[0]])
    return seeds, len(rows), out.getvalue()


def write_ranges(runs, only_check):
    seeds, count, text = ranges_text(runs)
    path = os.path.join(runs, "ranges.csv")
    if only_check:
        with open(path) as f:
            if f.read() != text:
                print(f"FAIL: {path} is not that of the seeds' summaries: run python3 tools/demo_report.py ranges")
                return 1
        print(f"{path} is current ({count} ranges over seeds {seeds})")
        return 0
    with open(path + ".partial", "w") as f:
        f.write(text)
    os.replace(path + ".partial", path)
    print(f"{path}: {count} ranges over seeds {seeds}")
    return 0


def read_ranges(path):
    rows = read_rows(path)
    return {(float(r["content_percent"]), r["quantity"]): (float(r["min"]), float(r["max"]), r["seeds"]) for r in rows}


def inside(name, value, low, high, widen=0.0):
    """Within the seeds' range (widened by `widen` times its width); the
    energy residual by its magnitude (smaller is better)."""
    if name == "energy_relative_residual":
        return abs(value) <= (1 + widen) * max(abs(low), abs(high))
    margin = widen * (high - low)
    return low - margin <= value <= high + margin


def range_text(name, form, low, high):
    if name == "energy_relative_residual":
        return "within ±" + form.format(max(abs(low), abs(high)))
    return form.format(low) + " - " + form.format(high)


def demo_configuration(row):
    """Whether a summary row is a test the ranges are of: the demo's sphere count and confining stress."""
    return row["test"] == "triaxial" and row["spheres"] == "500" and float(row["confining_kPa"]) == 100


def check(run, ranges_path, strict, widen=0.0):
    expected = read_ranges(ranges_path)
    rows = read_rows(os.path.join(run, "summary.csv"))
    outside, unmatched = [], []
    seeds = next(iter(expected.values()))[2]
    if widen:
        print(f"(each range widened by {widen:g} of its width on either side)")
    print(f"{'test':<11} {'quantity':<32} {'this run':>10}   {'seeds ' + seeds + ' (min-max)':<24} inside")
    for row in rows:
        content = float(row["content_percent"])
        if not demo_configuration(row) or (content, QUANTITIES[0][0]) not in expected:
            unmatched.append(f"{row['test']} {content_label(row['content_percent'])} at {row['confining_kPa']} kPa, "
                             f"{row['spheres']} spheres")
            continue
        for name, label, form in QUANTITIES:
            low, high, _ = expected[(content, name)]
            value = float(row[name])
            ok = inside(name, value, low, high, widen)
            if not ok:
                outside.append(f"{content_label(row['content_percent'])} {label}")
            print(f"{content_label(row['content_percent']):<11} {label:<32} {form.format(value):>10}   "
                  f"{range_text(name, form, low, high):<24} {'yes' if ok else 'NO'}")
    if unmatched:
        print(f"no range for: {'; '.join(unmatched)} (the ranges are of the demo's tests: 500 spheres, 100 kPa, "
              "contents 0, 1, 3 %)")
    if outside:
        print(f"OUTSIDE the range of seeds {seeds}: {', '.join(outside)} (another compiler, flags or seed "
              "changes the microscopic path: compare several seeds, docs/validation.md#the-demo)")
    elif not unmatched:
        print(f"every number inside the range of seeds {seeds}")
    return 1 if (outside or unmatched) and strict else 0


# ---- the docs' blocks ----

def energy_shares(runs, seed, tag):
    """The shares of the boundary work at the end of the shear stage (the curve's last row)."""
    path = os.path.join(runs, f"seed{seed}", f"triaxial_{tag}.csv.gz")
    with gzip.open(path, "rt", newline="") as f:
        last = list(csv.DictReader(f))[-1]
    work = float(last["boundary_work_J"])
    return {k: float(last[k + "_J"]) / work for k in ("elastic", "sliding", "rolling", "twisting", "damping",
                                                     "kinetic", "released")}


def run_seconds(runs):
    values = []
    for d in seed_dirs(runs):
        path = os.path.join(d, "seconds")
        if os.path.exists(path):
            with open(path) as f:
                values.append(int(f.read().split()[0]))
    return min(values), max(values)


def blocks(runs):
    seeds, rows = ranges(runs)
    table = {(float(c), n): (lo, hi) for c, n, lo, hi in rows}
    seed1 = seed_summaries(runs)[seeds[0]]
    contents = [r["content_percent"] for r in seed1]
    span = f"{seeds[0]}-{seeds[-1]}"
    fast, slow = run_seconds(runs)
    residual = max(max(abs(lo), abs(hi)) for (c, n), (lo, hi) in table.items() if n == "energy_relative_residual")
    out = {}
    out["readme-status"] = (f"the demo's energy residual (the shear stage's imbalance over the walls' work) is at most "
                            f"{residual:.1e} over its tests on seeds {span}")
    out["readme-time"] = (f"the first call installs the packages and builds for a few minutes; the run itself takes "
                          f"{fast}-{slow} s on this project's 2-core machine")
    lines = [f"The demo (`bash scripts/demo.sh`: 500 spheres; uncemented, 1 % and 3 % at 100 kPa; seed 1) and "
             f"the same configuration on seeds {span} (`scripts/demo_seeds.sh`, committed in `docs/demo/`; this "
             f"table by `tools/demo_report.py docs`): seed 1's value, then the seeds' range (min-max). The demo "
             "prints its run against these ranges (`tools/demo_report.py check`). One run takes "
             f"{fast}-{slow} s on this project's 2-core machine.", "",
             "| test | " + " | ".join(label for _, label, _ in QUANTITIES) + " |",
             "|---" * (len(QUANTITIES) + 1) + "|"]
    for k, content in enumerate(contents):
        cells = []
        for name, _, form in QUANTITIES:
            lo, hi = table[(float(content), name)]
            cells.append(f"{form.format(float(seed1[k][name]))} ({range_text(name, form, lo, hi)})")
        lines.append(f"| {content_label(content)} | " + " | ".join(cells) + " |")
    lines.append("")
    shares = []
    for k, content in enumerate(contents):
        s = energy_shares(runs, seeds[0], seed1[k]["file_tag"])
        shares.append(f"{content_label(content)}: " + ", ".join(f"{name} {100 * v:.0f} %" for name, v in s.items()
                                                              if round(100 * v) > 0))
    lines.append("Where the walls' work goes over the shear stage (seed 1, shares of the boundary work): " +
                 "; ".join(shares) + ".")
    out["validation"] = "\n".join(lines)
    return out


def replace_blocks(text, generated, path):
    out, pos, found = [], 0, set()
    while True:
        start = text.find("<!-- demo:", pos)
        if start < 0:
            break
        name = text[start + len("<!-- demo:"):text.index(" -->", start)]
        end_marker = f"<!-- /demo:{name} -->"
        end = text.find(end_marker, start)
        if end < 0 or name not in generated:
            sys.exit(f"demo_report: {path}: block {name!r} has no end marker or no generator")
        body_start = text.index("-->", start) + 3
        out.append(text[pos:body_start])
        out.append(generated[name])
        pos = end
        found.add(name)
    out.append(text[pos:])
    return "".join(out), found


def docs(runs, only_check):
    generated = blocks(runs)
    stale, used = [], set()
    for rel in ("README.md", "docs/validation.md"):
        path = os.path.join(ROOT, rel)
        with open(path) as f:
            text = f.read()
        new, found = replace_blocks(text, generated, rel)
        used |= found
        if new != text:
            stale.append(rel)
            if not only_check:
                with open(path + ".partial", "w") as f:
                    f.write(new)
                os.replace(path + ".partial", path)
    missing = set(generated) - used
    if missing:
        sys.exit(f"demo_report: no block for {sorted(missing)} in README.md or docs/validation.md")
    if only_check and stale:
        print(f"FAIL: the demo's numbers in {', '.join(stale)} are not those of docs/demo: run "
              "python3 tools/demo_report.py docs and commit")
        return 1
    print("the demo's numbers in README.md and docs/validation.md are " +
          ("current" if only_check else "written") + " (docs/demo)")
    return 0


def main(argv):
    if len(argv) < 2 or argv[1] not in ("ranges", "check", "docs"):
        sys.exit(__doc__.strip())
    args = [a for a in argv[2:] if not a.startswith("--")]
    flags = [a for a in argv[2:] if a.startswith("--")]
    if argv[1] == "ranges":
        return write_ranges(args[0] if args else RUNS, "--check" in flags)
    if argv[1] == "check":
        if not args:
            sys.exit(__doc__.strip())
        widen = next((float(f.split("=", 1)[1]) for f in flags if f.startswith("--widen=")), 0.0)
        return check(args[0], args[1] if len(args) > 1 else os.path.join(RUNS, "ranges.csv"), "--strict" in flags,
                     widen)
    return docs(args[0] if args else RUNS, "--check" in flags)


if __name__ == "__main__":
    sys.exit(main(sys.argv))
