"""What a newcomer meets first (issue 36): each formula's docstring names its
arguments with their units and domains and a value outside a domain is
refused; plain lists work as arrays; shapes that do not broadcast are a
ValueError naming the arguments; repr() shows the parameters' values; the
programs' progress bar has a total and a unit and leaves nothing behind when
the run fails."""

import inspect
import re
import sys
import types

import numpy as np
import pytest

import bondlaw
import bondlaw.examples

# A point inside every formula's domain, argument by argument.
INSIDE = {
    "harmonic_mean_radius": [1e-4, 2e-4],
    "bond_diameter": [0.29, 2e-4],
    "bond_thickness": [1e-5, 1e-6, 2e-4],
    "bond_volume": [5.8e-5, 1e-6, 2e-4],
    "sphere_volume": [1e-4],
    "bond_normal_stiffness": [3.5e7, 5.8e-5, 0.05, 3.4],
    "bond_tangential_stiffness": [1e4, 0.2],
    "bond_rolling_stiffness": [3.5e7, 5.8e-5, 0.05, 3.4],
    "bond_twisting_stiffness": [1e-6, 0.2],
    "particle_normal_stiffness": [0.7e9, 1e-4],
    "particle_rolling_stiffness": [1.4e5, 1.5e-5],
    "particle_twisting_stiffness": [2.8e4, 1.5e-5],
    "compression_geometry_factor": [0.05, 3.4, 1.444, 0.702, 0.168],
    "compressive_bond_strength": [1.6, 80e6, 5.8e-5],
    "tensile_bond_strength": [1.0, 7e6, 5.8e-5],
    "normalized_normal_force": [0.01, 0.3, 0.02],
    "strength_factor": [0.5, 0.055, 0.439, 0.696],
    "shear_bond_strength": [0.2, 0.3, 0.02],
    "rolling_bond_strength": [0.2, 0.3, 0.02, 5.8e-5],
    "twisting_bond_strength": [0.2, 0.3, 0.02, 5.8e-5],
    "bond_size_density": [0.3, 0.29, 0.2],
    "critical_time_step": [1e4, 1e4, 1e-6, 1e-6, 1e-8, 1e-16, 1e-4, 1e-8, 1e-16, 1e-4],
}


def arguments(name):
    return list(inspect.signature(getattr(bondlaw, name)).parameters)


def test_every_formula_has_an_inside_point():
    assert sorted(INSIDE) == sorted(bondlaw.FORMULAS)


@pytest.mark.parametrize("name", sorted(INSIDE))
def test_docstring_names_each_argument_with_its_unit_and_domain(name):
    f = getattr(bondlaw, name)
    doc = f.__doc__
    names = arguments(name)
    # The C++ function's own argument names, in order (pybind11's signature line).
    cxx = re.match(r"\w+\((.*)\) ->", getattr(bondlaw._core.f64, name).__doc__).group(1)
    assert names == [a.split(":")[0].strip() for a in cxx.split(",")]
    for argument in names:
        line = next((l for l in doc.splitlines() if l.strip().startswith(argument + ":")), None)
        assert line is not None, f"{name}: {argument} not described"
        assert re.search(r"(\[[^\],]+\]|dimensionless), in [\[(][-\w.]+, [-\w.]+[\])]", line), \
            f"{name}: {argument} has no unit or no domain: {line}"
    assert "Returns" in doc


def test_the_ratios_are_stated_as_the_code_defines_them():
    doc = bondlaw.bond_normal_stiffness.__doc__
    assert "m = Hb/Db" in doc and "n = Ds/Db" in doc
    assert "Ds = 2 R" in doc


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_a_value_outside_the_domain_is_refused(dtype):
    # Inside: m = 0.01 (make_bond's floor) is finite; Eq. 7 is finite at m = 0.
    assert np.isfinite(bondlaw.bond_normal_stiffness(*np.array([3.5e7, 5.8e-5, 0.01, 3.4], dtype)))
    assert np.isfinite(bondlaw.bond_rolling_stiffness(*np.array([3.5e7, 5.8e-5, 0.0, 3.4], dtype)))
    # Outside: Eq. 3 diverges at m = 0 (it was inf, silently).
    with pytest.raises(ValueError, match=r"bond_normal_stiffness: m = 0(\.0)? is outside .*\(0, inf\)"):
        bondlaw.bond_normal_stiffness(*np.array([3.5e7, 5.8e-5, 0.0, 3.4], dtype))
    with pytest.raises(ValueError, match=r"bond_normal_stiffness: m\[2\] = -0.1 is outside"):
        bondlaw.bond_normal_stiffness(3.5e7, 5.8e-5, np.array([0.1, 0.2, -0.1], dtype), 3.4)
    with pytest.raises(ValueError, match=r"bond_normal_stiffness: Db = -5.8e-05 is outside .*\(0, inf\)"):
        bondlaw.bond_normal_stiffness(dtype(3.5e7), dtype(-5.8e-5), dtype(0.05), dtype(3.4))
    with pytest.raises(ValueError, match=r"bond_rolling_stiffness: n = 0.5 is outside .*\[1, inf\)"):
        bondlaw.bond_rolling_stiffness(dtype(3.5e7), dtype(5.8e-5), dtype(0.05), dtype(0.5))
    with pytest.raises(ValueError, match=r"bond_tangential_stiffness: nu_b = 0.5 is outside .*\(-1, 0.5\)"):
        bondlaw.bond_tangential_stiffness(dtype(1e4), dtype(0.5))
    with pytest.raises(ValueError, match=r"bond_thickness: r = 0.00011 with Ds = 0.0002 is outside .*r <= Ds/2"):
        bondlaw.bond_thickness(dtype(1.1e-4), dtype(0.0), dtype(2e-4))
    assert np.isfinite(bondlaw.bond_thickness(dtype(1e-4), dtype(0.0), dtype(2e-4)))


@pytest.mark.parametrize("name", sorted(INSIDE))
def test_every_argument_has_its_domain_checked(name):
    inside = INSIDE[name]
    assert np.isfinite(getattr(bondlaw, name)(*inside))
    for k, argument in enumerate(arguments(name)):
        for outside in (np.nan, np.inf, -np.inf):
            if (name, argument, outside) in {("bond_size_density", "beta_b", -np.inf)}:
                continue  # a value, not a parameter: every finite one is inside
            values = list(inside)
            values[k] = outside
            with pytest.raises(ValueError, match=rf"^{name}: {argument} = -?(nan|inf) is outside"):
                getattr(bondlaw, name)(*values)


def test_lists_and_tuples_are_arrays():
    array = bondlaw.bond_normal_stiffness(np.array([3.5e7, 7e7]), 5.8e-5, 0.05, 3.4)
    assert (bondlaw.bond_normal_stiffness([3.5e7, 7e7], 5.8e-5, 0.05, 3.4) == array).all()
    assert (bondlaw.bond_normal_stiffness((3.5e7, 7e7), 5.8e-5, 0.05, 3.4) == array).all()
    grid = bondlaw.bond_normal_stiffness(3.5e7, 5.8e-5, [[0.01], [0.05]], [2, 3, 5])  # nested lists, integers
    assert grid.shape == (2, 3) and grid.dtype == np.float64
    assert grid[1, 2] == bondlaw.bond_normal_stiffness(3.5e7, 5.8e-5, 0.05, 5.0)
    assert (bondlaw.bond_normal_stiffness(Eb=[3.5e7, 7e7], Db=5.8e-5, m=0.05, n=3.4) == array).all()
    # A list with a float32 array: numpy's result type (float64 for a list of Python floats).
    assert bondlaw.sphere_volume([1e-4, 2e-4]).dtype == np.float64
    assert bondlaw.sphere_volume(np.float32([1e-4, 2e-4])).dtype == np.float32
    # Vector arguments and Section 3's arrays take lists too.
    k = bondlaw.contact_kinematics([0, 0, 0], (0, 0, 0), [0, 0, 0], 1e-4, [0, 0, 2e-4], [0, 0, 0], [0, 0, 0],
                                   1e-4, 1e-8)
    assert k.normal.tolist() == [0, 0, 1]
    sites = bondlaw.cement_pairs([0, 1], [1, 2], [1e-4, 1e-4], [1e-4, 1e-4], [0.0, 1e-6])
    assert sites["Db"].shape == (2,)
    with pytest.raises(TypeError, match=r"sphere_volume: R = \['a'\]: expected real numbers"):
        bondlaw.sphere_volume(["a"])


def test_shapes_that_do_not_broadcast_name_the_arguments():
    with pytest.raises(ValueError, match=re.escape(
            "bond_normal_stiffness: Eb has shape (3,), Db (4,): they do not broadcast")):
        bondlaw.bond_normal_stiffness(np.ones(3) * 3.5e7, [5.8e-5] * 4, 0.05, 3.4)
    with pytest.raises(ValueError, match=re.escape(
            "critical_time_step: Ks has shape (2,), inertia2 (3,): they do not broadcast")):
        bondlaw.critical_time_step(1e4, [1e4, 1e4], 1e-6, 1e-6, 1e-8, 1e-16, 1e-4, 1e-8, [1e-16] * 3, 1e-4)
    # Shapes that broadcast still do.
    assert bondlaw.bond_normal_stiffness([[3.5e7]] * 2, [5.8e-5] * 4, 0.05, 3.4).shape == (2, 4)


def test_repr_shows_the_values():
    namespace = vars(bondlaw)
    for made in (bondlaw.ParticleParameters(friction=0.3), bondlaw.BondMaterial(tensile_strength=5e6),
                 bondlaw.FailureFit(C1=1.5, shear=(0.05, 0.4, 0.7)),
                 bondlaw.PostFailureParameters(slip_measure=bondlaw.SlipMeasure.path_length)):
        text = repr(made)
        again = eval(text, namespace)  # the repr is the call that makes it
        assert type(again) is type(made) and repr(again) == text
        fields = [k for k, v in vars(type(made)).items() if isinstance(v, property)]
        assert fields and all(getattr(again, k) == getattr(made, k) for k in fields)
    assert repr(bondlaw.BondMaterial()).startswith("BondMaterial(youngs_modulus=35000000.0, poisson_ratio=0.2, ")
    assert "tensile_strength=5000000.0" in repr(bondlaw.BondMaterial(tensile_strength=5e6))
    assert "slip_measure=SlipMeasure.path_length" in repr(
        bondlaw.PostFailureParameters(slip_measure=bondlaw.SlipMeasure.path_length))
    for dtype, suffix in ((np.float64, "64"), (np.float32, "32")):
        law = bondlaw.ContactLaw(material=bondlaw.BondMaterial(tensile_strength=5e6), dtype=dtype)
        assert repr(law).startswith(f"ContactLaw{suffix}(particle=ParticleParameters(youngs_modulus=700000000.0")
        assert "tensile_strength=5000000.0" in repr(law)
        k = bondlaw.contact_kinematics([0, 0, 0], [0, 0, 0], [0, 0, 0], 1e-4, [0, 0, 2e-4], [0, 0, 0], [0, 0, 0],
                                       1e-4, 1e-8, dtype=dtype)
        assert re.match(rf"Kinematics{suffix}\(normal=array\(\[0\., 0\., 1\.\].*dt=[0-9.e-]+\)$", repr(k)), repr(k)
        bond = law.make_bond(1e-4, 1e-4, 0.29 * 2e-4, 0.0)
        result = law.step(law.form_bond(bondlaw.State(dtype), bond, 0.0), bond, k)
        assert repr(result.loads).startswith(f"Loads{suffix}(force=array(")
        assert repr(result.event).startswith(f"BreakageEvent{suffix}(mode=FailureMode.intact, ")
        assert repr(result).startswith(f"StepResult{suffix}(state=State(")


class RecordedBar:
    """tqdm's interface as examples.run uses it, recording the calls."""
    bars = []
    watch = None  # an output directory: whether the first update came before the run ended

    def __init__(self, total=None, unit="it", leave=True, **options):
        self.total, self.unit, self.leave, self.options = total, unit, leave, options
        self.n, self.closed_with = 0, None
        self.watch, self.seen_before_end = RecordedBar.watch, None
        RecordedBar.bars.append(self)

    def update(self, k=1):
        assert self.closed_with is None
        self.n += k
        if self.watch is not None and self.seen_before_end is None:  # the first update
            self.seen_before_end = not (self.watch / "summary.csv").exists()  # written last

    def refresh(self):
        pass

    def close(self):
        self.closed_with = self.leave


@pytest.fixture
def recorded_bars(monkeypatch):
    RecordedBar.bars, RecordedBar.watch = [], None
    monkeypatch.setitem(sys.modules, "tqdm", types.SimpleNamespace(tqdm=RecordedBar))
    return RecordedBar.bars


def program_or_skip():
    try:
        return bondlaw.examples.program("cemented_triaxial")
    except FileNotFoundError:
        pytest.skip("examples not built")


def test_progress_bar_has_a_total_and_a_unit(recorded_bars):
    program_or_skip()
    bondlaw.examples.triaxial(spheres=20, contents=[0, 1], confining=[5e4, 1e5], shear_steps=11, strain=0.01)
    bondlaw.examples.unconfined(spheres=20, contents=(1,), shear_steps=50, strain=0.01)
    bondlaw.examples.triaxial(spheres=20, shear_steps=7, strain=0.01)  # the program's default contents: 0, 1, 3
    totals = [(bar.total, bar.unit, bar.n, bar.closed_with) for bar in recorded_bars]
    assert totals == [(2 * 2 * 11, "shear step", 44, True), (50, "shear step", 50, True),
                      (3 * 7, "shear step", 21, True)]


def test_progress_bar_moves_while_the_program_runs(recorded_bars, tmp_path):
    program_or_skip()
    RecordedBar.watch = tmp_path
    bondlaw.examples.triaxial(out=str(tmp_path), spheres=20, contents=[0, 1], shear_steps=20000, strain=0.01)
    assert recorded_bars[0].seen_before_end is True  # not every line at once when the program exits


def test_no_bar_is_left_by_a_failed_run(recorded_bars, capfd, monkeypatch):
    program_or_skip()
    with pytest.raises(RuntimeError, match="--spheres"):
        bondlaw.examples.triaxial(spheres=5, contents=[0])
    assert [bar.closed_with for bar in recorded_bars] == [False]  # cleared, not left on screen
    # With tqdm itself: a run that fails at once shows no bar at all.
    monkeypatch.delitem(sys.modules, "tqdm")
    pytest.importorskip("tqdm")
    capfd.readouterr()
    with pytest.raises(RuntimeError, match="--spheres"):
        bondlaw.examples.triaxial(spheres=5, contents=[0])
    assert capfd.readouterr().err == ""
