"""The formulas from Python equal the C++ functions bit for bit, in float64
and float32, with numpy broadcasting (the reference: a C++ program built with
the module's flags, tests/formula_reference.cpp)."""

import os
import subprocess

import numpy as np
import pytest

import bondlaw

# Each formula's arguments: (low, high) of a uniform draw, in the model's ranges.
ARGUMENTS = {
    "harmonic_mean_radius": [(5e-5, 2e-4), (5e-5, 2e-4)],
    "bond_volume": [(2e-5, 1e-4), (0, 1e-5), (2e-4, 4e-4)],
    "sphere_volume": [(5e-5, 2e-4)],
    "bond_thickness": [(0, 2e-5), (0, 1e-5), (2e-4, 4e-4)],
    "bond_normal_stiffness": [(1e7, 1e9), (2e-5, 1e-4), (0.01, 1.0), (1.0, 10.0)],
    "bond_tangential_stiffness": [(1e3, 1e6), (-0.5, 0.45)],
    "bond_rolling_stiffness": [(1e7, 1e9), (2e-5, 1e-4), (0.01, 1.0), (1.0, 10.0)],
    "bond_twisting_stiffness": [(1e-7, 1e-4), (-0.5, 0.45)],
    "compression_geometry_factor": [(0, 1), (1, 10), (1, 2), (-1, 1), (-0.5, 0.5)],
    "strength_factor": [(-0.1, 1.1), (0, 0.1), (0.2, 0.5), (0.5, 0.8)],
    "compressive_bond_strength": [(0.5, 3), (1e7, 1e8), (2e-5, 1e-4)],
    "tensile_bond_strength": [(0.5, 3), (1e6, 1e7), (2e-5, 1e-4)],
    "bond_size_density": [(0, 0.6), (0.2, 0.4), (0.01, 0.2)],
    "critical_time_step": [(1e3, 1e6), (1e3, 1e6), (1e-8, 1e-5), (1e-8, 1e-5), (1e-9, 1e-8), (1e-17, 1e-16),
                           (5e-5, 1e-4), (1e-9, 1e-8), (1e-17, 1e-16), (5e-5, 1e-4)],
}
REFERENCE = os.environ.get("BONDLAW_FORMULA_REFERENCE")


def reference(name, dtype, columns):
    """The C++ results for each row of `columns` (exact, as hexadecimal floats)."""
    scalar = "32" if dtype == np.float32 else "64"
    lines = [" ".join([name, scalar] + [float(c[k]).hex() for c in columns]) for k in range(len(columns[0]))]
    out = subprocess.run([REFERENCE], input="\n".join(lines) + "\n", capture_output=True, text=True, check=True)
    return np.array([float.fromhex(v) for v in out.stdout.split()])


@pytest.mark.skipif(not REFERENCE, reason="BONDLAW_FORMULA_REFERENCE (set by ctest) names the C++ reference")
@pytest.mark.parametrize("dtype", [np.float64, np.float32])
@pytest.mark.parametrize("name", sorted(ARGUMENTS))
def test_bit_for_bit_against_cpp(name, dtype):
    rng = np.random.default_rng(7)
    columns = [rng.uniform(low, high, 300).astype(dtype) for low, high in ARGUMENTS[name]]
    got = getattr(bondlaw, name)(*columns)
    assert got.dtype == dtype and got.shape == (300,)
    want = reference(name, dtype, columns)
    same = (got.astype(np.float64) == want) | (np.isnan(want) & np.isnan(got))
    assert same.all(), f"{name}: {np.count_nonzero(~same)} of 300 differ, e.g. {got[~same][:3]} vs {want[~same][:3]}"


def test_every_formula_has_a_reference_case():
    assert sorted(set(bondlaw.FORMULAS) - set(ARGUMENTS)) == sorted(
        ["bond_diameter", "normalized_normal_force", "particle_normal_stiffness", "particle_rolling_stiffness",
         "particle_twisting_stiffness", "rolling_bond_strength", "shear_bond_strength",
         "twisting_bond_strength"])  # one-line products, checked by hand below


def test_scalars_in_float_out_and_broadcasting():
    value = bondlaw.bond_normal_stiffness(3.5e7, 5.8e-5, 0.05, 100 / 29)
    assert isinstance(value, float)
    grid = bondlaw.bond_normal_stiffness(3.5e7, 5.8e-5, np.linspace(0.01, 0.5, 4)[:, None], np.array([2.0, 3.0, 5.0]))
    assert grid.shape == (4, 3) and grid.dtype == np.float64
    assert grid[1, 2] == bondlaw.bond_normal_stiffness(3.5e7, 5.8e-5, float(np.linspace(0.01, 0.5, 4)[1]), 5.0)
    f32 = bondlaw.sphere_volume(np.float32([1e-4, 2e-4]))
    assert f32.dtype == np.float32
    assert bondlaw.sphere_volume(np.float32(1e-4)) == pytest.approx(4.18879e-12, rel=1e-6)


def test_hand_values():
    # Table 1 and Eqs. 9-11, 15 by hand.
    assert bondlaw.particle_normal_stiffness(0.7e9, 1e-4) == 2 * 0.7e9 * 1e-4
    assert bondlaw.bond_diameter(0.29, 2e-4) == 0.29 * 2e-4
    assert bondlaw.harmonic_mean_radius(1.0, 3.0) == pytest.approx(1.5, rel=1e-15)
    assert bondlaw.normalized_normal_force(-1.0, 3.0, 1.0) == 0.0
    assert bondlaw.shear_bond_strength(0.5, 3.0, 1.0) == 2.0
    assert bondlaw.rolling_bond_strength(0.5, 3.0, 1.0, 2e-4) == pytest.approx(2e-4, rel=1e-15)
    assert bondlaw.twisting_bond_strength(0.25, 3.0, 1.0, 2e-4) == pytest.approx(1e-4, rel=1e-15)
    assert bondlaw.particle_rolling_stiffness(2.0, 0.5) == pytest.approx(2.0 * 0.25 / 4, rel=1e-15)
    assert bondlaw.sphere_volume(1.0) == pytest.approx(4.18879020478639098, rel=1e-15)
    assert bondlaw.strength_factor(0.0, 0.1, 0.4, 0.7) == 0.0
    assert bondlaw.bond_size_density(0.29, 0.29, 0.0) == float("inf")
    assert bondlaw.bond_size_density(0.3, 0.29, 0.0) == 0.0


def test_sampler_and_pair_draws():
    draws = bondlaw.bond_size_samples(0.29, 0.2, 200000, seed=3)
    assert draws.min() >= 0.09 and draws.max() <= 0.49
    assert draws.mean() == pytest.approx(0.29, abs=4 * 0.2 / 3 / np.sqrt(200000))
    assert (bondlaw.bond_size_samples(0.29, 0.0, 10) == 0.29).all()
    z = bondlaw.pair_standard_normal(np.uint64(1), np.arange(1000, dtype=np.uint64), np.uint64(5000))
    assert z.shape == (1000,) and np.abs(z).max() <= 3
    assert bondlaw.pair_standard_normal(1, 7, 9) == bondlaw.pair_standard_normal(1, 9, 7)
    with pytest.raises(ValueError, match="distribution.beta_0 \\+ w"):
        bondlaw.bond_size_samples(0.9, 0.2, 10)
