"""Calibration: one parameter found so that a measured quantity hits a target."""

import math
import numbers
from dataclasses import dataclass, field


@dataclass
class Calibration:
    value: float            # the parameter found (the best run's)
    measured: float         # what the measure gave there
    target: float
    converged: bool         # within the tolerance before the budget ran out
    runs: list = field(default_factory=list)  # (parameter, measured) of every run, in order

    def __str__(self):
        state = "converged" if self.converged else "NOT converged"
        return (f"{state}: parameter {self.value:.6g} gives {self.measured:.6g} (target {self.target:.6g}) "
                f"after {len(self.runs)} runs")


def _number(name, value):
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise TypeError(f"calibrate: {name} = {value!r} is not a number")
    return float(value)


def calibrate(measure, target, low, high, *, tolerance=0.01, budget=12, log_scale=True):
    """Finds x in [low, high] with |measure(x) - target| <= tolerance |target|.

    `measure` must be monotone on the bracket (a strength against sigma_t, a
    peak stress against a bond content...). Both ends are run first; if they
    do not bracket the target, ValueError says what they gave. Then the
    Illinois false-position method (on log x with log_scale, the natural
    scale of moduli and strengths) within at most `budget` runs in all.
    Returns a Calibration with every run, converged or not.

    The arguments are checked before any run (ValueError naming the argument
    and its valid range): target finite and nonzero (the tolerance is relative
    to it), low and high finite with low < high (and low > 0 on the log scale),
    tolerance in (0, inf), budget an integer >= 3. An exception from a run
    (the measure's own, a non-finite measured value, ends that do not bracket
    the target, KeyboardInterrupt) is re-raised with the runs made so far as
    its attribute `runs`: the (parameter, measured) pairs of Calibration.runs."""
    if not callable(measure):
        raise TypeError(f"calibrate: measure = {measure!r} is not callable")
    t, lo, hi, tol, n = (_number(name, value) for name, value in
                         (("target", target), ("low", low), ("high", high), ("tolerance", tolerance),
                          ("budget", budget)))
    if not math.isfinite(t) or t == 0:
        raise ValueError(f"calibrate: target = {target}; valid range: finite and nonzero "
                         "(the tolerance is relative to |target|)")
    for name, value, x in (("low", low, lo), ("high", high, hi)):
        if not math.isfinite(x):
            raise ValueError(f"calibrate: {name} = {value}; valid range: finite")
    if not lo < hi:
        raise ValueError(f"calibrate: low = {low}, high = {high}: need low < high")
    if log_scale and lo <= 0:
        raise ValueError(f"calibrate: low = {low}: the log scale needs low > 0 (or log_scale=False)")
    if not 0 < tol < math.inf:
        raise ValueError(f"calibrate: tolerance = {tolerance}; valid range: (0, inf)")
    if not (n >= 3 and n.is_integer()):
        raise ValueError(f"calibrate: budget = {budget} runs; valid range: an integer in [3, inf)")
    runs = []
    try:
        return _calibrate(measure, t, lo, hi, tol, int(n), log_scale, runs)
    except BaseException as error:  # Ctrl-C too: a run can take minutes
        try:
            error.runs = list(runs)
        except AttributeError:  # an exception type without attributes: raised as it is
            pass
        raise


def _calibrate(measure, target, low, high, tolerance, budget, log_scale, runs):
    """calibrate's search on checked arguments; each run is appended to `runs` as it ends."""
    def run(x):
        y = float(measure(x))
        if not math.isfinite(y):
            raise ValueError(f"calibrate: the measure gave {y} at {x}")
        runs.append((x, y))
        return y

    to = math.log if log_scale else (lambda x: x)
    back = math.exp if log_scale else (lambda u: u)
    ya, yb = run(low), run(high)
    a, b = to(low), to(high)
    fa, fb = ya - target, yb - target

    def best():
        x, y = min(runs, key=lambda r: abs(r[1] - target))
        return Calibration(x, y, target, abs(y - target) <= tolerance * abs(target), list(runs))

    if fa * fb > 0:
        raise ValueError(f"calibrate: the target {target:.6g} is not between the ends: {ya:.6g} at {low:.6g}, "
                         f"{yb:.6g} at {high:.6g}")
    side = 0
    while len(runs) < budget and not best().converged:
        u = (a * fb - b * fa) / (fb - fa)
        fu = run(back(u)) - target
        if fu * fb > 0:
            b, fb = u, fu
            if side == -1:
                fa /= 2
            side = -1
        else:
            a, fa = u, fu
            if side == 1:
                fb /= 2
            side = 1
    return best()
