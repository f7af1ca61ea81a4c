"""Parameter sets: the paper's basic set by default, keyword arguments, and
the C++ messages as ValueError for invalid values."""

import pytest

import bondlaw


def test_defaults_are_the_basic_set():
    p = bondlaw.ParticleParameters()
    assert (p.youngs_modulus, p.stiffness_ratio, p.friction, p.contact_size_factor, p.crushing_factor) == (
        0.7e9, 5.0, 0.5, 0.15, 4.0)
    assert p.density == 2650.0
    b = bondlaw.BondMaterial()
    assert b.youngs_modulus == pytest.approx(0.05 * 0.7e9)
    assert (b.poisson_ratio, b.compressive_strength, b.tensile_strength) == (0.2, 80e6, 7e6)
    f = bondlaw.FailureFit()
    assert (f.C1, f.C2, f.C3) == (1.444, 0.702, 0.168) and f.shear == (0.055, 0.439, 0.696)
    assert bondlaw.PostFailureParameters().crushed_fn == 0.9


def test_keywords():
    assert bondlaw.BondMaterial(tensile_strength=5e6).tensile_strength == 5e6
    assert bondlaw.PostFailureParameters(slip_measure=bondlaw.SlipMeasure.path_length).slip_measure == \
        bondlaw.SlipMeasure.path_length
    with pytest.raises(TypeError):
        bondlaw.BondMaterial(5e6)  # keywords only


@pytest.mark.parametrize("make, message", [
    (lambda: bondlaw.ParticleParameters(youngs_modulus=-1), r"particle.youngs_modulus \(Ep\) = -1 is invalid"),
    (lambda: bondlaw.ParticleParameters(contact_size_factor=1.5), r"particle.contact_size_factor .* valid range: \(0, 1\]"),
    (lambda: bondlaw.ParticleParameters(density=float("nan")), r"particle.density \(rho\) = nan"),
    (lambda: bondlaw.BondMaterial(poisson_ratio=0.7), r"bond.poisson_ratio \(nu_b\) = 0.7 is invalid; valid range: \(-1, 0.5\)"),
    (lambda: bondlaw.BondMaterial(compressive_strength=0), r"bond.compressive_strength \(sigma_c\) = 0"),
    (lambda: bondlaw.FailureFit(C1=-1), r"fit.C1 = -1"),
    (lambda: bondlaw.PostFailureParameters(crushed_fn=2), r"post_failure.crushed_fn = 2 is invalid; valid range: \(0, 1\]"),
])
def test_invalid_values_raise_value_error_naming_the_parameter(make, message):
    with pytest.raises(ValueError, match=message):
        make()


def test_make_bond_checks_its_geometry():
    law = bondlaw.ContactLaw()
    with pytest.raises(ValueError, match="Db"):
        law.make_bond(1e-4, 1e-4, 3e-4, 0.0)  # Db > Ds
