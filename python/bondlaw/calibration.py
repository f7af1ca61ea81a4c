"""Calibration: one parameter found so that a measured quantity hits a target."""

import math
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


def calibrate(measure, target, low, high, *, tolerance=0.01, budget=12, log_scale=True):
    """Finds x in [low, high] with |measure(x) - target| <= tolerance |target|.

    `measure` must be monotone on the bracket (a strength against sigma_t, a
    peak stress against a bond content...). Both ends are run first; if they
    do not bracket the target, ValueError says what they gave. Then the
    Illinois false-position method (on log x with log_scale, the natural
    scale of moduli and strengths) within at most `budget` runs in all.
    Returns a Calibration with every run, converged or not."""
    if not (low < high) or (log_scale and low <= 0):
        raise ValueError(f"calibrate: need 0 < low < high (log scale) or low < high, got [{low}, {high}]")
    if budget < 3:
        raise ValueError(f"calibrate: budget = {budget} runs is too few; valid range: [3, inf)")
    if not (tolerance > 0):
        raise ValueError(f"calibrate: tolerance = {tolerance}; valid range: (0, inf)")
    runs = []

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
