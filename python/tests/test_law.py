"""One contact's step from Python, and the batched step over numpy columns:
the same numbers as the scalar step, contact by contact, bit for bit; the
columns the caller holds are the ones stepped (no copies)."""

import os
import re
import subprocess
import sys

import numpy as np
import pytest

import bondlaw

R = 1e-4


def pulled_pair(law, speed=1e-3, dtype=np.float64, bond=None):
    bond = bond or law.make_bond(R, R, 0.29 * 2 * R, 0.0)
    state = law.form_bond(bondlaw.State(dtype), bond, 0.0)
    for step in range(100000):
        k = bondlaw.contact_kinematics([0, 0, 0], [0, 0, 0], [0, 0, 0], R, [0, 0, 2 * R + speed * 1e-8 * step],
                                       [0, 0, speed], [0, 0, 0], R, 1e-8, dtype=dtype)
        result = law.step(state, bond, k)
        state = result.state
        if result.event:
            return step, result
    raise AssertionError("no breakage")


def test_a_pulled_bond_breaks_in_tension_as_the_cpp_example():
    law = bondlaw.ContactLaw()
    step, result = pulled_pair(law)
    assert result.event.mode == bondlaw.FailureMode.tension
    assert result.event.kind == bondlaw.BondKind.parallel
    assert result.state.bond == bondlaw.BondKind.none
    # examples/host_loop pulls the same pair at 1e-3 m/s with dt = 1e-8 s (its output test in ctest):
    # the bond carries its tensile strength Rnt = chi_t sigma_t pi Db^2/4 at breakage.
    bond = law.make_bond(R, R, 0.29 * 2 * R, 0.0)
    assert -result.event.diagnostics.normal_force == pytest.approx(bond.strength.Rnt, rel=2e-3)
    assert result.event.released_energy > 0


def test_float32_law_and_unbonded_step():
    law32 = bondlaw.ContactLaw(dtype=np.float32)
    step32, result32 = pulled_pair(law32, dtype=np.float32)
    step64, _ = pulled_pair(bondlaw.ContactLaw())
    assert abs(step32 - step64) <= 2
    assert isinstance(result32.loads.force, np.ndarray) and result32.loads.force.dtype == np.float32
    law = bondlaw.ContactLaw()
    k = bondlaw.contact_kinematics([0, 0, 0], [0, 0, 0], [0, 0, 0], R, [0, 0, 2 * R - 1e-9], [0, 0, 0], [0, 0, 0], R,
                                   1e-8)
    r = law.step(bondlaw.State(), None, k)  # an unbonded contact: Table 1's normal spring
    assert r.loads.normal_force == pytest.approx(2 * 0.7e9 * (R / 1) * 1e-9 / 1, rel=1e-6)
    assert law.elastic_energy(r.state, None, 1e-9, R, R) == pytest.approx(0.5 * 2 * 0.7e9 * R * 1e-18, rel=1e-6)
    assert 0 < law.critical_time_step(r.state, None, 1e-9, R, R) < 1e-5


def random_scene(law, n, rng):
    """n contacts: parallel bonds, serial bonds and unbonded contacts, and a kinematics generator."""
    states, bonds = [], []
    for i in range(n):
        kind = i % 3
        if kind == 2:
            bonds.append(bondlaw._core.Bond64())
            states.append(bondlaw.State())
        else:
            bond = law.make_bond(R, R * (1 + 0.1 * rng.random()), (0.2 + 0.2 * rng.random()) * 2 * R,
                                 0.0 if kind == 0 else 2e-6 * rng.random())
            bonds.append(bond)
            states.append(law.form_bond(bondlaw.State(), bond, 0.0 if kind == 0 else -bond.radius * 0))
    return states, bonds


def fill_kinematics(k, rng, step):
    n = k.size
    normal = rng.normal(size=(3, n))
    k.normal[:] = normal / np.linalg.norm(normal, axis=0)
    k.overlap[:] = 1e-9 * np.sin(0.01 * step + np.arange(n)) - 2e-7 * (np.arange(n) % 3 == 1)
    k.contact_velocity[:] = 2e-3 * rng.normal(size=(3, n))
    k.relative_angular_velocity[:] = 20 * rng.normal(size=(3, n))
    k.frame_rotation[:] = 1e-7 * rng.normal(size=(3, n))
    k.radius1[:] = R
    k.radius2[:] = R * 1.05


def one_kinematics(k, i):
    one = bondlaw.Kinematics()
    for name in ("normal", "contact_velocity", "relative_angular_velocity", "frame_rotation"):
        setattr(one, name, getattr(k, name)[:, i])
    for name in ("overlap", "radius1", "radius2"):
        setattr(one, name, float(getattr(k, name)[i]))
    one.dt = k.dt
    return one


def test_batched_step_equals_the_scalar_step_bit_for_bit():
    law = bondlaw.ContactLaw(material=bondlaw.BondMaterial(tensile_strength=2e5, compressive_strength=5e6))
    rng = np.random.default_rng(5)
    n = 60
    states, bonds = random_scene(law, n, rng)
    contacts = bondlaw.Contacts(n)
    for i in range(n):
        contacts.set(i, states[i], bonds[i])
    k = bondlaw.KinematicsColumns(n, dt=1e-8)
    loads = bondlaw.LoadColumns(n)
    broken_batched, broken_scalar = [], []
    for step in range(300):
        fill_kinematics(k, rng, step)
        events = law.step_batch(contacts, k, loads)
        broken_batched += [(step, int(e["index"]), int(e["mode"])) for e in events]
        for i in range(n):
            r = law.step(states[i], bonds[i], one_kinematics(k, i))
            states[i] = r.state
            if r.event:
                broken_scalar.append((step, i, int(r.event.mode)))
            assert np.array_equal(r.loads.force, loads.force[:, i]), (step, i)
            assert np.array_equal(r.loads.moment, loads.moment[:, i]), (step, i)
            assert r.loads.normal_force == loads.normal_force[i]
    for i in range(n):
        assert contacts.get_state(i) == states[i], i
    assert broken_batched == broken_scalar
    assert len(broken_batched) >= 5  # breakage (pass 2) exercised


def bonded_batch(law, n):
    """n parallel bonds along z, formed unloaded, with their kinematics and loads columns."""
    contacts = bondlaw.Contacts(n)
    bond = law.make_bond(R, R, 0.29 * 2 * R, 0.0)
    contacts.set(slice(None), law.form_bond(bondlaw.State(), bond, 0.0), bond)
    k = bondlaw.KinematicsColumns(n, dt=1e-8)
    k.normal[2] = 1
    k.radius1[:] = k.radius2[:] = R
    return contacts, k, bondlaw.LoadColumns(n)


def test_no_copy_the_callers_arrays_are_stepped():
    law = bondlaw.ContactLaw()
    n = 10
    contacts, k, loads = bonded_batch(law, n)
    k.contact_velocity[0] = 1e-3
    held = contacts.state.bond_shear_force  # the array the user holds
    address = held.ctypes.data
    law.step_batch(contacts, k, loads)
    assert held.ctypes.data == address and contacts.state.bond_shear_force is held
    assert (held[0] != 0).all() and np.array_equal(loads.force[0], held[0])  # the bond's shear force, in place
    # What would need a copy is refused, naming the column.
    contacts.state.slip = np.zeros(2 * n)[::2]
    with pytest.raises(ValueError, match=r"contacts.state.slip: expected a writeable C-contiguous float64 array of shape \(10,\).*not C-contiguous.*no copy"):
        law.step_batch(contacts, k, loads)
    contacts.state.slip = np.zeros(n, dtype=np.float32)
    with pytest.raises(ValueError, match="contacts.state.slip: .*got float32"):
        law.step_batch(contacts, k, loads)
    contacts.state.slip = np.zeros(n)
    k.dt = 0.0
    with pytest.raises(ValueError, match="kinematics.dt = 0"):
        law.step_batch(contacts, k, loads)
    k.dt = 1e-8
    with pytest.raises(ValueError, match="as many contacts"):
        law.step_batch(contacts, bondlaw.KinematicsColumns(n + 1, dt=1e-8), loads)


def test_breakage_events_as_a_structured_array():
    law = bondlaw.ContactLaw()
    contacts, k, loads = bonded_batch(law, 4)
    k.overlap[:] = [-1e-12, -1e-6, -1e-12, -1e-6]  # contacts 1 and 3 pulled far beyond their strength
    events = law.step_batch(contacts, k, loads)
    assert events.dtype == bondlaw.EVENT_DTYPE
    assert list(events["index"]) == [1, 3]
    assert all(events["mode"] == int(bondlaw.FailureMode.tension))
    assert (events["released_energy"] > 0).all()
    assert list(contacts.state.bond) == [1, 0, 1, 0]


# A second thread drops every column while step_batch runs without the GIL:
# the call must hold the arrays (they are large enough that numpy returns
# them to the system, so a pass over freed ones is a segfault). In a child
# interpreter, so that a crash is a failed test and a fresh allocator.
DROPPED_DURING_THE_CALL = r"""
import gc, sys, threading, time
import numpy as np
import bondlaw

sys.path.insert(0, sys.argv[1])  # this file's folder: its bonded_batch
from test_law import R, bonded_batch

n = 1_000_000
law = bondlaw.ContactLaw()


def batch():
    contacts, k, loads = bonded_batch(law, n)
    k.overlap[1::100] = -1e-6  # every 100th contact pulled apart: its bond breaks
    return contacts, k, loads, law.make_bond(R, R, 0.29 * 2 * R, 0.0)


def attempt(delay):
    contacts, k, loads, bond = batch()
    times = {}

    def drop():
        time.sleep(delay)
        times["drop"] = time.perf_counter()
        contacts.state.__dict__.clear()
        contacts.bond.__dict__.clear()
        contacts.flags = None
        for group in (k, loads):
            for name in [name for name in group.__dict__ if name not in ("size", "dt")]:
                setattr(group, name, None)
        gc.collect()
        times["dropped"] = time.perf_counter()

    dropper = threading.Thread(target=drop)
    dropper.start()
    times["start"] = time.perf_counter()
    try:
        events = law.step_batch(contacts, k, loads)
    except (AttributeError, TypeError):  # dropped before the call bound them
        events = None
    times["end"] = time.perf_counter()
    dropper.join()
    return events, times, bond


for delay in (0.005, 0.02, 0.05):  # longer if the first was too soon (the call had not bound them)
    events, t, bond = attempt(delay)
    if events is not None and t["start"] < t["drop"] and t["dropped"] < t["end"]:
        break
else:
    raise SystemExit("the columns were never dropped during a call")
assert np.array_equal(events["index"], np.arange(1, n, 100))
assert (events["mode"] == int(bondlaw.FailureMode.tension)).all()
assert np.allclose(-events["normal_force"], bond.normal_stiffness * 1e-6, rtol=1e-9)
assert np.allclose(events["released_energy"], 0.5 * bond.normal_stiffness * 1e-12, rtol=1e-9)
print(f"dropped {1e3 * (t['drop'] - t['start']):.1f} ms into a {1e3 * (t['end'] - t['start']):.1f} ms call; "
      f"{len(events)} events as expected")
"""


def test_step_batch_holds_its_columns_while_another_thread_drops_them():
    child = subprocess.run([sys.executable, "-c", DROPPED_DURING_THE_CALL, os.path.dirname(os.path.abspath(__file__))],
                           capture_output=True, text=True, timeout=300)
    print(child.stdout, child.stderr)
    assert child.returncode == 0, f"the interpreter died (exit status {child.returncode}): {child.stderr[-2000:]}"
    assert "events as expected" in child.stdout


def test_bytes_outside_their_range_are_refused_naming_column_and_row():
    law = bondlaw.ContactLaw()
    contacts, k, loads = bonded_batch(law, 20)
    k.contact_velocity[0] = 1e-3
    before = contacts.state.bond_shear_force.copy()
    bad = [(contacts.state.bond, 17, 200, "contacts.state.bond[17] = 200: not a BondKind (0 none, 1 parallel, 2 serial)"),
           (contacts.bond.kind, 3, 3, "contacts.bond.kind[3] = 3: not a BondKind (0 none, 1 parallel, 2 serial)"),
           (contacts.bond.breakable, 5, 2, "contacts.bond.breakable[5] = 2: a flag must be 0 or 1")]
    for column, row, value, message in bad:
        good = column[row]
        column[row] = value
        with pytest.raises(ValueError, match=re.escape(message)):
            law.step_batch(contacts, k, loads)
        column[row] = good
    # Refused before anything was stepped.
    assert np.array_equal(contacts.state.bond_shear_force, before) and not loads.force.any()
    law.step_batch(contacts, k, loads)
    assert contacts.state.bond_shear_force[0].all()


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_contact_kinematics_refuses_non_finite_input_and_coincident_centres(dtype):
    zero, at = [0, 0, 0], [0, 0, 2e-4]
    k = bondlaw.contact_kinematics(zero, zero, zero, 1e-4, at, zero, zero, 1e-4, 1e-8, dtype=dtype)
    assert k.overlap == pytest.approx(0, abs=1e-9)
    with pytest.raises(ValueError, match="x1 = .nan"):
        bondlaw.contact_kinematics([np.nan, 0, 0], zero, zero, 1e-4, at, zero, zero, 1e-4, 1e-8, dtype=dtype)
    with pytest.raises(ValueError, match="coincide"):
        bondlaw.contact_kinematics(at, zero, zero, 1e-4, at, zero, zero, 1e-4, 1e-8, dtype=dtype)
    with pytest.raises(ValueError, match=r"R2 = -0.0001\d* is out of range \(0, inf\)"):
        bondlaw.contact_kinematics(zero, zero, zero, 1e-4, at, zero, zero, -1e-4, 1e-8, dtype=dtype)


def test_cement_pairs_refuses_a_nan_gap_and_coincident_centres():
    ids = np.array([0, 1]), np.array([1, 2])
    radii = np.array([1e-4, 1e-4])
    with pytest.raises(ValueError, match="spheres 1 and 2: radii"):
        bondlaw.cement_pairs(*ids, radii, radii, np.array([0.0, np.nan]))
    with pytest.raises(ValueError, match="the centres apart"):
        bondlaw.cement_pairs(*ids, radii, radii, np.array([0.0, -2e-4]))
    with pytest.raises(ValueError, match="radii -0.0001"):
        bondlaw.cement_pairs(*ids, -radii, -radii, np.array([0.0, 0.0]), m0=0)
