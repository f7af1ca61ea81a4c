"""Section 3 from Python, the calibration helper, and the example programs
called from Python (their CSV columns as numpy arrays; Ctrl-C stops them)."""

import os
import signal
import threading
import time

import numpy as np
import pytest

import bondlaw


def candidate_pairs(n=400, seed=2):
    rng = np.random.default_rng(seed)
    i = rng.integers(0, 1000, n).astype(np.uint64)
    j = i + 1 + rng.integers(0, 1000, n).astype(np.uint64)
    r1, r2 = rng.uniform(0.8e-4, 1.2e-4, n), rng.uniform(0.8e-4, 1.2e-4, n)
    gap = np.where(rng.random(n) < 0.6, 0.0, rng.uniform(0, 1e-5, n))
    return i, j, r1, r2, gap


def test_cement_pairs_rules_and_order_independence():
    i, j, r1, r2, gap = candidate_pairs()
    sites = bondlaw.cement_pairs(i, j, r1, r2, gap, beta_0=0.29, w=0.2, m0=0.1, seed=4)
    Ds = 2 * bondlaw.harmonic_mean_radius(r1, r2)
    assert np.all(np.abs(sites["beta_b"] - 0.29) <= 0.2)
    assert np.array_equal(sites["bonded"], sites["Hb"] <= 0.1 * sites["Db"])
    assert np.allclose(sites["Db"], sites["beta_b"] * Ds, rtol=1e-15)
    assert np.array_equal(sites["volume"] > 0, sites["bonded"])
    order = np.random.default_rng(1).permutation(len(i))  # swapped ids and another order: the same draws
    again = bondlaw.cement_pairs(j[order], i[order], r2[order], r1[order], gap[order], beta_0=0.29, seed=4)
    assert np.array_equal(again["beta_b"], sites["beta_b"][order])
    with pytest.raises(ValueError, match=r"cementation.defects = 1.5 is invalid"):
        bondlaw.cement_pairs(i, j, r1, r2, gap, defects=1.5)


def test_cementation_refuses_ids_that_are_not_non_negative_integers_and_mismatched_shapes():
    i, j, r1, r2, gap = candidate_pairs(8)
    solids = float(np.sum(bondlaw.sphere_volume(np.full(300, 1e-4))))

    def with_value(a, index, value, dtype):
        a = a.astype(dtype)
        a[index] = value
        return a
    bad = [({"sphere1": with_value(i, 3, 1.7, float)}, r"sphere1\[3\] = 1.7: ids must be non-negative integers"),
           ({"sphere1": with_value(i, 0, np.nan, float)}, r"sphere1\[0\] = nan: ids must be non-negative integers"),
           ({"sphere2": with_value(j, 2, -1, np.int64)}, r"sphere2\[2\] = -1: ids must be non-negative integers"),
           ({"sphere2": with_value(j, 5, 2.0 ** 60, float)}, r"sphere2\[5\] = 1.15.*e\+18: ids must be non-negative "
                                                              r"integers \(a float id at most 2\^53"),
           ({"sphere1": i > 500}, r"sphere1 has dtype bool: ids must be non-negative integers"),
           ({"sphere1": i.reshape(2, 4)}, r"sphere1 has shape \(2, 4\): one value per pair, a 1-D array"),
           ({"radius1": np.stack([r1, r1])}, r"radius1 has shape \(2, 8\): one value per pair"),
           ({"gap": 0.0}, r"gap has shape \(\): one value per pair"),
           ({"sphere2": j[:7]}, r"sphere2 has 7 values, sphere1 8: one value per pair"),
           ({"gap": gap[:5]}, r"gap has 5 values, sphere1 8: one value per pair")]
    for change, message in bad:
        pairs = {"sphere1": i, "sphere2": j, "radius1": r1, "radius2": r2, "gap": gap} | change
        with pytest.raises(ValueError, match="cement_pairs: " + message):
            bondlaw.cement_pairs(**pairs)
        with pytest.raises(ValueError, match="beta0_for_content: " + message):
            bondlaw.beta0_for_content(0.01, **pairs, solids_volume=solids)
    # Integer-valued floats are ids (exact up to 2^53): the same draws as the integers.
    as_floats = bondlaw.cement_pairs(i.astype(float), j.astype(float), r1, r2, gap, seed=4)
    assert np.array_equal(as_floats["beta_b"], bondlaw.cement_pairs(i, j, r1, r2, gap, seed=4)["beta_b"])
    assert np.array_equal(bondlaw.cement_pairs(list(i.astype(int)), j.astype(np.int32), r1, r2, gap)["Db"],
                          bondlaw.cement_pairs(i, j, r1, r2, gap)["Db"])
    # pair_standard_normal broadcasts its ids and seed: each is checked the same way.
    with pytest.raises(ValueError, match=r"pair_standard_normal: sphere1 = 1.7: ids must be non-negative integers"):
        bondlaw.pair_standard_normal(1, 1.7, 9)
    with pytest.raises(ValueError, match=r"pair_standard_normal: sphere2\[1, 0\] = -3: ids must be non-negative"):
        bondlaw.pair_standard_normal(1, 7, np.array([[2], [-3]]))
    with pytest.raises(ValueError, match=r"pair_standard_normal: seed = -1: seeds must be non-negative integers"):
        bondlaw.pair_standard_normal(-1, 7, 9)
    assert bondlaw.pair_standard_normal(1.0, 7.0, 9) == bondlaw.pair_standard_normal(1, 7, 9)


def test_beta0_for_content_reaches_the_content():
    i, j, r1, r2, gap = candidate_pairs()
    solids = float(np.sum(bondlaw.sphere_volume(np.full(300, 1e-4))))
    beta0 = bondlaw.beta0_for_content(0.01, i, j, r1, r2, gap, solids, w=0.1, seed=4)
    sites = bondlaw.cement_pairs(i, j, r1, r2, gap, beta_0=beta0, w=0.1, seed=4)
    assert sites["volume"].sum() / solids == pytest.approx(0.01, rel=0.01)
    with pytest.raises(ValueError, match="cannot be reached"):
        bondlaw.beta0_for_content(0.9, i, j, r1, r2, gap, solids)


def test_calibrate_an_analytic_measure_and_its_errors():
    calls = []

    def measure(x):
        calls.append(x)
        return 3 * x ** 0.8
    result = bondlaw.calibrate(measure, 30.0, 1.0, 1000.0, tolerance=1e-4, budget=20)
    assert result.converged and abs(result.measured - 30) <= 30e-4
    assert result.value == pytest.approx((10) ** (1 / 0.8), rel=2e-4)
    assert len(result.runs) == len(calls) <= 20
    with pytest.raises(ValueError, match="not between the ends"):
        bondlaw.calibrate(measure, 1e6, 1.0, 10.0)
    short = bondlaw.calibrate(lambda x: x ** 3, 2.0, 0.5, 100.0, tolerance=1e-12, budget=4)
    assert not short.converged and len(short.runs) == 4


def test_calibrate_refuses_bad_arguments_before_any_run():
    calls = []

    def measure(x):
        calls.append(x)
        return x
    nan, inf = float("nan"), float("inf")
    for bad, message in [({"target": nan}, r"target = nan; valid range: finite and nonzero"),
                         ({"target": -inf}, r"target = -inf; valid range"),
                         ({"target": 0.0}, r"target = 0.0; valid range: finite and nonzero"),
                         ({"low": nan}, r"low = nan; valid range: finite"),
                         ({"high": inf}, r"high = inf; valid range: finite"),
                         ({"low": 10.0}, r"low = 10.0, high = 10.0: need low < high"),
                         ({"low": 0.0}, r"low = 0.0: the log scale needs low > 0"),
                         ({"low": -1.0, "log_scale": True}, r"low = -1.0: the log scale needs low > 0"),
                         ({"tolerance": nan}, r"tolerance = nan; valid range: \(0, inf\)"),
                         ({"tolerance": 0}, r"tolerance = 0; valid range: \(0, inf\)"),
                         ({"tolerance": inf}, r"tolerance = inf; valid range: \(0, inf\)"),
                         ({"budget": 2}, r"budget = 2 runs; valid range: an integer in \[3, inf\)"),
                         ({"budget": 3.5}, r"budget = 3.5 runs; valid range: an integer in \[3, inf\)"),
                         ({"budget": float("inf")}, r"budget = inf runs; valid range")]:
        arguments = {"target": 2.0, "low": 1.0, "high": 10.0} | bad
        with pytest.raises(ValueError, match="calibrate: " + message):
            bondlaw.calibrate(measure, **arguments)
    assert calls == []  # none of them ran the measure
    with pytest.raises(TypeError, match="calibrate: target = '2' is not a number"):
        bondlaw.calibrate(measure, "2", 1.0, 10.0)
    # Below zero without the log scale is fine.
    assert bondlaw.calibrate(measure, -2.0, -10.0, 10.0, log_scale=False).converged


def test_calibrate_attaches_the_runs_so_far_to_an_exception():
    done = []

    def measure(x):
        if len(done) == 4:
            raise RuntimeError("the solver diverged")
        done.append((x, 3 * x ** 0.8))
        return 3 * x ** 0.8
    with pytest.raises(RuntimeError, match="the solver diverged") as caught:
        bondlaw.calibrate(measure, 30.0, 1.0, 1000.0, tolerance=1e-9, budget=20)
    assert caught.value.runs == done and len(done) == 4  # runs 1-4 kept, as the result's runs are
    with pytest.raises(ValueError, match="not between the ends") as caught:
        bondlaw.calibrate(lambda x: x, 1e6, 1.0, 10.0)
    assert caught.value.runs == [(1.0, 1.0), (10.0, 10.0)]
    with pytest.raises(ValueError, match="the measure gave nan at 10") as caught:
        bondlaw.calibrate(lambda x: x if x < 5 else float("nan"), 3.0, 1.0, 10.0)
    assert caught.value.runs == [(1.0, 1.0)]


def test_calibrate_sigma_t_to_a_bonded_pairs_tensile_strength():
    # The strength a pulled pair shows is Rnt = chi_t sigma_t pi Db^2/4: found from the runs, not from the formula.
    R, Db = 1e-4, 0.29 * 2e-4

    def breaking_force(sigma_t):
        law = bondlaw.ContactLaw(material=bondlaw.BondMaterial(tensile_strength=sigma_t))
        bond = law.make_bond(R, R, Db, 0.0)
        state = law.form_bond(bondlaw.State(), bond, 0.0)
        contacts = bondlaw.Contacts(1)
        contacts.set(0, state, bond)
        k = bondlaw.KinematicsColumns(1, dt=1e-8)
        k.normal[2] = 1
        k.radius1[:] = k.radius2[:] = R
        loads = bondlaw.LoadColumns(1)
        for step in range(1, 100000):
            k.overlap[0] = -2e-10 * step  # 6e-6 N a step on Kn,b ~ 3e4 N/m
            events = law.step_batch(contacts, k, loads)
            if len(events):
                return -events["normal_force"][0]
        raise AssertionError("no breakage")
    target = 5.0e-3  # N
    result = bondlaw.calibrate(breaking_force, target, 1e5, 2e7, tolerance=2e-3, budget=12)
    assert result.converged, result
    assert result.value * np.pi * Db ** 2 / 4 == pytest.approx(target, rel=4e-3)


def test_bonded_pair_program_from_python():
    try:
        bondlaw.examples.program("bonded_pair")
    except FileNotFoundError:
        pytest.skip("examples not built")
    result = bondlaw.examples.bonded_pair(bond="parallel", path="tension", steps=500)
    assert "tension" in result["summary"]
    assert all(isinstance(v, np.ndarray) for k, v in result.items() if k != "summary")
    assert len(next(iter(v for k, v in result.items() if k != "summary"))) > 100
    with pytest.raises(RuntimeError, match="--path"):
        bondlaw.examples.bonded_pair(path="sideways")


def test_triaxial_from_python_and_ctrl_c_stops_it():
    try:
        bondlaw.examples.program("cemented_triaxial")
    except FileNotFoundError:
        pytest.skip("examples not built")
    result = bondlaw.examples.triaxial(spheres=40, contents=[0, 1], shear_steps=500, strain=0.01, progress=False)
    assert set(result) == {"log", 0.0, 1.0}
    curve = result[1.0]["curve"]
    assert curve["q_kPa"].max() > 0 and len(curve["axial_strain"]) > 3
    assert "breakage" in result[1.0]
    assert result[1.0]["peak_q_kPa"] == curve["q_kPa"].max()
    # A confining-pressure list: one test per content and pressure, keyed by both.
    both = bondlaw.examples.triaxial(spheres=40, contents=[0, 1], confining=[5e4, 2e5], shear_steps=300, strain=0.01,
                                     progress=False)
    assert set(both) == {"log", (0.0, 5e4), (1.0, 5e4), (0.0, 2e5), (1.0, 2e5)}
    assert all(both[k]["p_at_peak_kPa"] > 0 for k in both if k != "log")
    ucs = bondlaw.examples.unconfined(spheres=40, contents=[0, 1], shear_steps=1000, strain=0.01, progress=False)
    assert np.isnan(ucs[1.0]["curve"]["volumetric_strain"]).all()  # the walls do not bound the sample
    assert ucs[1.0]["peak_q_kPa"] > 3 * ucs[0.0]["peak_q_kPa"]
    # Ctrl-C during a long run: the program is stopped, KeyboardInterrupt reaches the caller.
    timer = threading.Timer(1.0, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    started = time.time()
    with pytest.raises(KeyboardInterrupt):
        bondlaw.examples.triaxial(spheres=2000, contents=[0], progress=False)
    timer.cancel()
    assert time.time() - started < 30
    assert not any("cemented_triaxial" in open(f"/proc/{p}/cmdline").read()
                   for p in os.listdir("/proc") if p.isdigit() and os.path.exists(f"/proc/{p}/cmdline")
                   and int(p) != os.getpid() and _is_child(int(p)))


def _is_child(pid):
    try:
        with open(f"/proc/{pid}/stat") as f:
            return int(f.read().rsplit(")", 1)[1].split()[1]) == os.getpid()
    except (OSError, ValueError, IndexError):
        return False
