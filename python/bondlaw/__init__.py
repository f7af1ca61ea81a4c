"""bondlaw: the 3D bonded contact model of Shen, Jiang & Thornton (Computers
and Geotechnics 75, 2016) from Python.

The formulas (vectorized over numpy arrays, float64 and float32), the
parameter sets, one contact's step, the batched step over numpy columns the
caller owns (no copies), Section 3's cementation and calibration helpers.
Units are SI; normal forces are positive in compression. See docs/python.md.

    import bondlaw
    law = bondlaw.ContactLaw()                                  # the paper's basic set
    bond = law.make_bond(1e-4, 1e-4, 0.29 * 2e-4, 0.0)          # R1, R2, Db, Hb [m]
    state = law.form_bond(bondlaw.State(), bond, 0.0)
    k = bondlaw.contact_kinematics([0, 0, 0], [0, 0, 0], [0, 0, 0], 1e-4, [0, 0, 2.000001e-4], [0, 0, 0], [0, 0, 0],
                                   1e-4, 1e-8)                 # 0.1 nm apart: the bond in tension
    print(law.step(state, bond, k).loads.force)                 # [0 0 -3.0e-06] N
"""

import inspect as _inspect

import numpy as _np

from . import _core, _formulas
from ._core import (  # noqa: F401  (the public names)
    BondKind,
    BondMaterial,
    CrushedNormal,
    FailureFit,
    FailureMode,
    ParticleParameters,
    PostFailureParameters,
    ShrinkingMoments,
    SlipMeasure,
    bond_size_samples,
)

FORMULAS = [name for name in dir(_core.f64) if not name.startswith("_")]

for _name in FORMULAS:
    globals()[_name] = _formulas.make(_name, getattr(_core.f64, _name), getattr(_core.f32, _name))
del _name

_EXACT_FLOAT_INTEGERS = 2.0 ** 53  # a float above this may already be a rounded id


def _ids(function, name, value, what="ids"):
    """`value` as uint64 ids: integers >= 0, or integer-valued floats up to
    2^53; anything else a ValueError naming the first bad element (the C++
    side would truncate 1.7 to 1 and wrap -1 to 2^64 - 1)."""
    a = _np.asarray(value)
    if a.dtype.kind == "u":
        return a.astype(_np.uint64, copy=False)
    if a.dtype.kind == "i":
        bad = a < 0
    elif a.dtype.kind == "f":
        with _np.errstate(invalid="ignore"):
            bad = ~((a >= 0) & (a <= _EXACT_FLOAT_INTEGERS) & (a == _np.floor(a)))  # NaN is bad too
    else:
        raise ValueError(f"{function}: {name} has dtype {a.dtype}: {what} must be non-negative integers")
    if bad.any():
        where = _np.unravel_index(int(_np.argmax(bad)), a.shape)
        index = "[" + ", ".join(str(int(k)) for k in where) + "]" if a.ndim else ""
        x = a[where]
        note = (" (a float id at most 2^53, where floats stop being exact integers)"
                if a.dtype.kind == "f" and x > _EXACT_FLOAT_INTEGERS else "")
        raise ValueError(f"{function}: {name}{index} = {x}: {what} must be non-negative integers{note}")
    return a.astype(_np.uint64)


def _pairs(function, sphere1, sphere2, radius1, radius2, gap):
    """The candidate pairs' five arrays, checked: 1-D, one value per pair, ids as _ids."""
    arrays = {}
    for name, value in (("sphere1", sphere1), ("sphere2", sphere2), ("radius1", radius1), ("radius2", radius2),
                        ("gap", gap)):
        a = _np.asarray(value)
        if a.ndim != 1:
            raise ValueError(f"{function}: {name} has shape {a.shape}: one value per pair, a 1-D array")
        if arrays and len(a) != len(arrays["sphere1"]):
            raise ValueError(f"{function}: {name} has {len(a)} values, sphere1 {len(arrays['sphere1'])}: "
                             "one value per pair")
        arrays[name] = _ids(function, name, a) if name.startswith("sphere") else a
    return list(arrays.values())


_PAIRS_RULES = """

sphere1, sphere2: the pairs' sphere ids, non-negative integers (integer-valued
floats up to 2^53 are taken as ids; 1.7, -1, NaN are refused); all five
arrays 1-D with one value per pair. A bad argument raises ValueError naming
it (and the element). The C++ function:
"""


def cement_pairs(sphere1, sphere2, radius1, radius2, gap, **parameters):
    """Section 3 (cementation.hpp): which candidate pairs get a bond, and its
    beta_b, Db, Hb, volume (a dict of arrays, one value per pair). Keywords:
    beta_0, w, m0, defects, seed (defaults below)."""
    return _core.cement_pairs(*_pairs("cement_pairs", sphere1, sphere2, radius1, radius2, gap), **parameters)


def beta0_for_content(content, sphere1, sphere2, radius1, radius2, gap, solids_volume, **parameters):
    """beta_0 giving the bond content Vb/Vs (a fraction) over these candidate
    pairs, by bisection (bond_size_for_content). Keywords: w, m0, defects,
    seed (defaults below)."""
    return _core.beta0_for_content(content, *_pairs("beta0_for_content", sphere1, sphere2, radius1, radius2, gap),
                                   solids_volume, **parameters)


def pair_standard_normal(seed, sphere1, sphere2):
    """A pair's truncated standard-normal draw (cementation.hpp), broadcast
    over arrays. seed, sphere1, sphere2: non-negative integers (integer-valued
    floats up to 2^53 too; 1.7, -1, NaN raise ValueError naming the argument
    and element)."""
    return _core.pair_standard_normal(_ids("pair_standard_normal", "seed", seed, "seeds"),
                                      _ids("pair_standard_normal", "sphere1", sphere1),
                                      _ids("pair_standard_normal", "sphere2", sphere2))


for _wrapper in (cement_pairs, beta0_for_content):
    _wrapper.__doc__ = _inspect.cleandoc(_wrapper.__doc__) + _PAIRS_RULES + getattr(_core, _wrapper.__name__).__doc__
del _wrapper

from .calibration import Calibration, calibrate  # noqa: F401
from . import examples  # noqa: F401

__all__ = [name for name in dir() if not name.startswith("_")]

EVENT_DTYPE = _core.event_dtype()


def _suffix(dtype):
    dtype = _np.dtype(dtype)
    if dtype == _np.float64:
        return "64"
    if dtype == _np.float32:
        return "32"
    raise TypeError(f"dtype must be float64 or float32, got {dtype}")


def ContactLaw(particle=None, material=None, fit=None, post_failure=None, dtype=_np.float64):
    """The contact law (full model with energy accounting) in float64 or float32.

    Each parameter set defaults to the paper's basic set; invalid values raise
    ValueError naming the parameter and its valid range."""
    cls = getattr(_core, "ContactLaw" + _suffix(dtype))
    return cls(particle or ParticleParameters(), material or BondMaterial(), fit or FailureFit(),
               post_failure or PostFailureParameters())


def State(dtype=_np.float64):
    """A fresh (zero) contact state with named fields."""
    return getattr(_core, "State" + _suffix(dtype))()


def Kinematics(dtype=_np.float64):
    """Empty kinematics of one contact (fill its fields, or use contact_kinematics)."""
    return getattr(_core, "Kinematics" + _suffix(dtype))()


def contact_kinematics(x1, v1, w1, R1, x2, v2, w2, R2, dt, dtype=_np.float64):
    """One contact's kinematics from its two spheres' positions, velocities,
    angular velocities and radii (kinematics.hpp). Raises ValueError, naming
    the argument, for a non-finite position or velocity, a radius or dt not
    in (0, inf), and centres that coincide (no normal)."""
    return getattr(_core, "contact_kinematics" + _suffix(dtype))(x1, v1, w1, R1, x2, v2, w2, R2, dt)


class Columns:
    """A group of numpy columns (one attribute per field of a table)."""

    def __init__(self, arrays):
        self.__dict__.update(arrays)

    def __repr__(self):
        fields = ", ".join(f"{name}{tuple(a.shape)}" for name, a in self.__dict__.items())
        return f"Columns({fields})"


def _allocate(group, size, dtype):
    """The columns of one group in one buffer: 64-byte aligned, and large
    ones a cache line further along the 4 KiB page each (so that the batch's
    streams do not alias in L1, as the C++ ContactArrays does)."""
    layout = [entry for entry in getattr(_core, "layout" + _suffix(dtype))() if entry[0] == group]
    shapes = [((rows, size) if rows else (size,), _np.dtype(column_dtype)) for _, _, rows, column_dtype in layout]
    offsets, end = [], 0
    for index, (shape, column_dtype) in enumerate(shapes):
        nbytes = int(_np.prod(shape)) * column_dtype.itemsize
        if nbytes >= 65536:
            end = -(-end // 4096) * 4096 + (index % 64) * 64
        else:
            end = -(-end // 64) * 64
        offsets.append(end)
        end += nbytes
    buffer = _np.zeros(end + 64, dtype=_np.uint8)
    start = (-buffer.ctypes.data) % 64
    arrays = {}
    for (_, name, _, _), (shape, column_dtype), offset in zip(layout, shapes, offsets):
        nbytes = int(_np.prod(shape)) * column_dtype.itemsize
        arrays[name] = buffer[start + offset:start + offset + nbytes].view(column_dtype).reshape(shape)
    return Columns(arrays)


def _assign(columns, name, value, index):
    column = getattr(columns, name)
    if hasattr(value, "Rnc"):  # BondStrength: its four columns
        value = [value.Rnc, value.Rnt, value.inv_normal_range, value.inv_moment_range]
    elif not isinstance(value, (int, float, bool, _np.ndarray)):
        value = int(value)  # an enumeration
    if column.ndim == 2:  # one row per component: a column of values for a slice or index array
        values = _np.asarray(value, dtype=column.dtype)
        column[:, index] = values if isinstance(index, int) else values[:, None]
    else:
        column[index] = value


class Contacts:
    """Structure-of-arrays storage of `size` contacts for ContactLaw.step_batch:
    `state.<field>` and `bond.<field>` are numpy arrays (vectors as (3, size)),
    stepped in place. Zero is a fresh unbonded contact."""

    def __init__(self, size, dtype=_np.float64):
        self.size = int(size)
        self.dtype = _np.dtype(dtype)
        self.state = _allocate("state", self.size, dtype)
        self.bond = _allocate("bond", self.size, dtype)
        self.flags = _np.zeros(self.size, dtype=_np.uint8)  # scratch of the batched pass

    def set(self, index, state, bond=None):
        """Stores one contact's state (and bond constants) at `index`
        (an int, a slice or an index array: the same values at each)."""
        for name in self.state.__dict__:
            _assign(self.state, name, getattr(state, name), index)
        if bond is not None:
            for name in self.bond.__dict__:
                _assign(self.bond, name, getattr(bond, name), index)

    def get_state(self, index):
        """Contact `index`'s state as a State object."""
        s = State(self.dtype)
        for name, column in self.state.__dict__.items():
            value = column[:, index] if column.ndim == 2 else column[index]
            current = getattr(s, name)
            if isinstance(current, _np.ndarray):
                setattr(s, name, value)
            elif isinstance(current, (float, int)) and not hasattr(current, "name"):
                setattr(s, name, type(current)(value))
            else:
                setattr(s, name, type(current)(int(value)))
        return s


class KinematicsColumns:
    """One step's kinematics of `size` contacts (kinematics.hpp's fields) and one dt."""

    def __init__(self, size, dt=0.0, dtype=_np.float64):
        self.size = int(size)
        self.dt = dt
        self.__dict__.update(_allocate("kinematics", self.size, dtype).__dict__)


class LoadColumns:
    """The loads of `size` contacts (what sphere 1 exerts on sphere 2)."""

    def __init__(self, size, dtype=_np.float64):
        self.size = int(size)
        self.__dict__.update(_allocate("loads", self.size, dtype).__dict__)
