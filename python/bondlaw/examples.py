"""The example programs as Python calls: their CSV columns as numpy arrays.

The programs are the C++ examples (examples/*.cpp) built with the project;
they are found in $BONDLAW_EXAMPLES_DIR, else the build tree this package
came from, else the installed package's programs/ directory, else on PATH.
Long runs show a progress bar (tqdm, if installed): the triaxial drivers'
bar counts the shear stages' steps against the total their options give,
and a failed run leaves no bar. Ctrl-C stops the program and raises
KeyboardInterrupt."""

import csv
import functools
import os
import re
import shutil
import signal
import subprocess
import tempfile

import numpy as np

try:
    from . import _paths
except ImportError:  # an installed package without a build tree
    _paths = None


def program(name):
    """The path of example program `name`: in $BONDLAW_EXAMPLES_DIR, the
    build tree this package came from, the installed package's programs/
    (scripts/python.sh puts them there), or on PATH."""
    installed = os.path.join(os.path.dirname(os.path.abspath(__file__)), "programs")
    for directory in (os.environ.get("BONDLAW_EXAMPLES_DIR"), getattr(_paths, "examples_dir", ""), installed):
        if directory and os.access(os.path.join(directory, name), os.X_OK):
            return os.path.join(directory, name)
    found = shutil.which(name)
    if not found:
        raise FileNotFoundError(f"bondlaw.examples: program {name} not found: run scripts/python.sh (it installs "
                                "them with the package), or build the examples (cmake -DBONDLAW_BUILD_EXAMPLES=ON) "
                                "and set BONDLAW_EXAMPLES_DIR")
    return found


def read_csv(path):
    """A CSV file with a header row as {column: numpy array}."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        raise ValueError(f"{path}: empty")
    header, body = rows[0], rows[1:]
    columns = {}
    for k, name in enumerate(header):
        values = [r[k] for r in body]
        try:
            columns[name] = np.array([float(v) for v in values])
        except ValueError:
            columns[name] = np.array(values)
    return columns


def _arguments(options):
    args = []
    for key, value in options.items():
        if value is None:
            continue
        args.append("--" + key.replace("_", "-"))
        if isinstance(value, (list, tuple)):
            args.append(",".join(repr(float(v)) if isinstance(v, float) else str(v) for v in value))
        else:
            args.append(repr(value) if isinstance(value, float) else str(value))
    return args


def run(name, options, total=None, progress=True, description=None, unit="line", count=None, messages=None):
    """Runs example `name` with --key value options; returns its standard
    output lines (the results). Its standard error (the progress) is read as
    it comes: appended to `messages` (a list) if given, and counted by a
    progress bar (tqdm, if installed): `count(line)` of each line (default
    1) against `total`, in `unit`; the bar shows after a second, so a run
    that fails at once shows none, and a failed or interrupted run clears it
    before the error reaches the caller."""
    command = [program(name)] + _arguments(options)
    bar = None
    if progress:
        try:
            from tqdm import tqdm
            bar = tqdm(total=total, desc=description or name, unit=unit, leave=True, delay=1.0)
        except ImportError:
            bar = None
    notes = []
    results = tempfile.TemporaryFile(mode="w+")  # not a pipe: only standard error is read as it comes
    child = subprocess.Popen(command, stdout=results, stderr=subprocess.PIPE, text=True, start_new_session=True)
    try:
        for line in child.stderr:  # unbuffered in the programs: each line as it is written
            notes.append(line.rstrip("\n"))
            if bar is not None:
                step = count(notes[-1]) if count else 1
                if step:
                    bar.update(step)
        child.wait()
    except KeyboardInterrupt:  # stop the program cleanly, then let the caller see the interrupt
        os.killpg(child.pid, signal.SIGTERM)
        try:
            child.wait(timeout=10)
        except subprocess.TimeoutExpired:
            os.killpg(child.pid, signal.SIGKILL)
            child.wait()
        raise
    finally:
        if bar is not None:
            if child.returncode != 0:  # failed, interrupted (or not waited for): no bar left on screen
                bar.leave = False
            bar.close()
        child.stderr.close()
    results.seek(0)
    lines = results.read().splitlines()
    results.close()
    if messages is not None:
        messages.extend(notes)
    if child.returncode != 0:
        raise RuntimeError(f"{name} {' '.join(command[1:])}: exit status {child.returncode}: "
                           + "\n".join(notes[-5:]).strip())
    return lines


@functools.lru_cache(maxsize=None)
def _defaults(path):
    """{option: default} from the program's --help ("--shear-steps N ...
    default: 40000"), {} where it has none."""
    try:
        text = subprocess.run([path, "--help"], capture_output=True, text=True, timeout=30).stdout
    except (OSError, subprocess.SubprocessError):
        return {}
    defaults, option = {}, None
    for line in text.splitlines():
        start = re.match(r"\s*--([\w-]+)", line)
        if start:
            option = start.group(1).replace("-", "_")
        elif option and "default: " in line:
            defaults[option] = line.rsplit("default: ", 1)[1].split()[0]
            option = None
    return defaults


_STRAIN_LINE = re.compile(r"\s+strain [-+0-9.eE]+ %")


def _shear_progress(options, test):
    """(total, count) for run(): every test's shear steps (contents x
    confining stresses, one stress unconfined), and the steps each output
    line stands for. cemented_triaxial prints a "strain" line every
    shear_steps // 5 steps (at least 1) and its "energy" line when a test's
    shear stage ends (the count is set to that test's end there)."""
    defaults = _defaults(program("cemented_triaxial"))

    def option(key):
        value = options.get(key)
        return defaults.get(key) if value is None else value

    def items(value):
        if value is None:
            return None
        if isinstance(value, (list, tuple)):
            return len(value)
        return len(str(value).split(",")) if isinstance(value, str) else 1

    contents, pressures = items(option("contents")), 1 if test == "unconfined" else items(option("confining"))
    steps = option("shear_steps")
    if contents is None or pressures is None or steps is None:
        return None, None  # a program without those defaults: a bar without a total
    steps = int(steps)
    every = max(1, steps // 5)
    counted = {"steps": 0, "tests": 0}

    def count(line):
        if _STRAIN_LINE.match(line):
            done = every
        elif line.startswith("  energy [J]:"):
            counted["tests"] += 1
            done = counted["tests"] * steps - counted["steps"]
        else:
            return 0
        counted["steps"] += done
        return done

    return contents * pressures * steps, count


def bonded_pair(**options):
    """One bonded pair driven to breakage (examples/bonded_pair): options as
    its command line (bond="serial", path="shear+rolling", sigma_t=7e6, ...).
    Returns the load history {column: array} and "summary", its breaking line."""
    with tempfile.TemporaryDirectory() as directory:
        path = os.path.join(directory, "pair.csv")
        lines = run("bonded_pair", {**options, "csv": path}, progress=False)
        result = read_csv(path)
    result["summary"] = lines[-1] if lines else ""
    return result


def triaxial(out=None, progress=True, test="triaxial", **options):
    """Drained triaxial tests of the reference integrator
    (examples/cemented_triaxial): options as its command line (spheres=500,
    contents=[0, 1, 3], confining=1e5 or a list [5e4, 1e5, 2e5], sigma_t=7e6,
    snapshots=[1, 5], ...). Returns {content: {"curve": {column: array},
    "breakage": {column: array}, "peak_q_kPa": float, "p_at_peak_kPa": float,
    and with snapshots "clusters", "bond_sizes"}} and "log" (its progress
    lines, then its results table); with several
    confining stresses the keys are (content, confining [Pa]) pairs."""
    with tempfile.TemporaryDirectory() as scratch:
        directory = out or scratch
        total, count = _shear_progress(options, test) if progress else (None, None)
        progress_lines = []
        lines = run("cemented_triaxial", {**options, "test": test, "out": directory}, total=total,
                    progress=progress, description=f"cemented_triaxial --test {test}", unit="shear step",
                    count=count, messages=progress_lines)
        return {"log": progress_lines + lines, **read_triaxial(directory, test)}


class IncompleteOutput(RuntimeError):
    """An output directory of a run that did not finish (interrupted, or still running)."""


def read_triaxial(directory, test="triaxial"):
    """The results of a finished cemented_triaxial run in `directory`, as
    triaxial() returns them (without "log"). Raises IncompleteOutput where
    the run did not finish: summary.csv (written last) missing, or a file
    still under its NAME.partial name."""
    partial = sorted(f for f in os.listdir(directory) if f.endswith(".partial"))
    summary_path = os.path.join(directory, "summary.csv")
    if partial or not os.path.exists(summary_path):
        raise IncompleteOutput(f"{directory}: the output of an unfinished run ("
                               + (f"incomplete files: {', '.join(partial)}" if partial else "no summary.csv")
                               + "): run it again")
    with open(summary_path, newline="") as f:
        summary = list(csv.DictReader(f))  # a row per test, with its files' tag ("1pct", "1.04pct_200kPa")
    several = len({row["confining_kPa"] for row in summary}) > 1
    result = {}
    for row in summary:
        tag = row["file_tag"]
        entry = {"curve": read_csv(os.path.join(directory, f"{test}_{tag}.csv"))}
        for key, name in (("breakage", "breakage"), ("clusters", "clusters"), ("bond_sizes", "bond_sizes")):
            path = os.path.join(directory, f"{name}_{tag}.csv")  # clusters, bond_sizes: with snapshots=[...]
            if os.path.exists(path):
                entry[key] = read_csv(path)
        entry["peak_q_kPa"] = float(np.nanmax(entry["curve"]["q_kPa"]))
        entry["p_at_peak_kPa"] = float(row["p_at_peak_kPa"])
        content = float(row["content_percent"])
        key = (content, float(row["confining_kPa"]) * 1e3) if several else content
        if key in result:
            raise ValueError(f"{summary_path}: two rows for {key}")
        result[key] = entry
    return result


def unconfined(out=None, progress=True, **options):
    """Unconfined compression (Fig. 17) of the reference integrator: cemented
    at 50 kPa, unloaded, compressed axially with the lateral walls withdrawn.
    Options and result as triaxial (confining unused); "peak_q_kPa" is the
    unconfined compressive strength of each content."""
    return triaxial(out=out, progress=progress, test="unconfined", **options)
