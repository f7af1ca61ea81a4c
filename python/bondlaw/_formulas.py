"""The formulas' Python face: each argument's meaning, unit and domain, the
checks of the arguments against them, and the docstrings made from them.
The numbers come from the C++ functions (bondlaw._core.f64, .f32) unchanged."""

import inspect

import numpy as np


class Domain:
    """An interval of valid values; inf is never inside (an open end)."""

    def __init__(self, low, high, closed_low, closed_high):
        self.low, self.high, self.closed_low, self.closed_high = low, high, closed_low, closed_high

    def inside(self, a):
        with np.errstate(invalid="ignore"):  # NaN compares false: outside
            above = a >= self.low if self.closed_low else a > self.low
            below = a <= self.high if self.closed_high else a < self.high
        return above & below

    def __str__(self):
        def number(x):
            return "inf" if x == np.inf else "-inf" if x == -np.inf else f"{x:g}"
        return (("[" if self.closed_low else "(") + number(self.low) + ", " + number(self.high)
                + ("]" if self.closed_high else ")"))


POSITIVE = Domain(0, np.inf, False, False)
NON_NEGATIVE = Domain(0, np.inf, True, False)
FINITE = Domain(-np.inf, np.inf, False, False)
SIZE_RATIO = Domain(1, np.inf, True, False)
POISSON = Domain(-1, 0.5, False, False)

# name: (what it is, unit, domain, why that domain, if it needs saying)
_SHARED = {
    "R1": ("radius of sphere 1", "m", POSITIVE, ""),
    "R2": ("radius of sphere 2", "m", POSITIVE, ""),
    "Ds": ("Ds = 2 R, the particle diameter the bond geometry uses (R: harmonic_mean_radius)", "m", POSITIVE, ""),
    "Db": ("bond diameter", "m", POSITIVE, ""),
    "Hb": ("bond thickness on the axis: the gap between the grains (0: a parallel bond, > 0: serial)", "m",
           NON_NEGATIVE, ""),
    "Eb": ("bond Young's modulus", "Pa", POSITIVE, ""),
    "m": ("m = Hb/Db, the bond slenderness ratio (geometry.hpp: slenderness_ratio)", "", NON_NEGATIVE, ""),
    "n": ("n = Ds/Db, the size ratio, Ds = 2 R the particle diameter (geometry.hpp: size_ratio); n >= 1: a bond "
          "no wider than the grain", "",
          SIZE_RATIO, ""),
    "nu_b": ("bond Poisson's ratio", "", POISSON, ""),
    "Rnc": ("compressive strength Rnc (Eq. 9a)", "N", POSITIVE, ""),
    "Rnt": ("tensile strength Rnt (Eq. 9b)", "N", POSITIVE, ""),
    "Rc": ("contact radius Rc = beta_c R (Table 1)", "m", NON_NEGATIVE, ""),
}

# Each formula: (what it computes, its result and unit, its arguments; an
# argument given as a name alone takes _SHARED's description).
_SPECS = {
    "harmonic_mean_radius": ("Table 1: R = 2 R1 R2/(R1 + R2), the contact's radius (R1 for equal spheres).",
                             "R [m]", ["R1", "R2"]),
    "bond_diameter": ("Eq. 15: Db = beta_b Ds.", "Db [m]", [
        ("beta_b", "bond size ratio Db/Ds", "", Domain(0, 1, False, True), "0 < Db <= Ds"), "Ds"]),
    "bond_thickness": ("Eq. 1: the bond's thickness h(r) at distance r from its axis (Hb on the axis, growing "
                       "with the grains' curvature).", "h(r) [m]", [
        ("r", "distance from the bond axis (within the bond: r <= Db/2)", "m", NON_NEGATIVE, ""), "Hb", "Ds"]),
    "bond_volume": ("The volume of bond material: the cylinder of diameter Db between the two grains' caps, "
                    "pi Db^3 [m/4 + d (3 - d^2)/24], d = 1/(n + sqrt(n^2 - 1)).", "volume [m^3]", [
        "Db", "Hb", "Ds"]),
    "sphere_volume": ("4/3 pi R^3: the solids of a packing (the bond content Vb/Vs).", "volume [m^3]", [
        ("R", "sphere radius", "m", POSITIVE, "")]),
    "bond_normal_stiffness": ("Eq. 3: the bond cylinder's normal stiffness Kn,b, the integral of "
                              "2 pi r Eb/h(r) over the bond (Eq. 2), in closed form.", "Kn,b [N/m]", [
        "Eb", "Db",
        ("m", _SHARED["m"][0], "", POSITIVE,
         "Eq. 3 diverges like ln(1/m) as m -> 0; ContactLaw.make_bond evaluates it at "
         "max(m, BondMaterial.min_slenderness), 0.01 by default"), "n"]),
    "bond_tangential_stiffness": ("Eq. 4: Ks,b = Kn,b/(2 (1 + nu_b)).", "Ks,b [N/m]", [
        ("Kn_b", "bond normal stiffness Kn,b (Eq. 3)", "N/m", NON_NEGATIVE, ""), "nu_b"]),
    "bond_rolling_stiffness": ("Eq. 7: the bond cylinder's rolling stiffness Kr,b, the integral of "
                               "pi r^3 Eb/h(r) over the bond (Eq. 6), in closed form (finite at m = 0).",
                               "Kr,b [N m/rad]", ["Eb", "Db", "m", "n"]),
    "bond_twisting_stiffness": ("Eq. 8: Kt,b = Kr,b/(1 + nu_b).", "Kt,b [N m/rad]", [
        ("Kr_b", "bond rolling stiffness Kr,b (Eq. 7)", "N m/rad", NON_NEGATIVE, ""), "nu_b"]),
    "particle_normal_stiffness": ("Table 1: Kn,p = 2 Ep R.", "Kn,p [N/m]", [
        ("Ep", "particle Young's modulus", "Pa", POSITIVE, ""),
        ("R", "R = 2 R1 R2/(R1 + R2), the contact's radius (harmonic_mean_radius)", "m", POSITIVE, "")]),
    "particle_rolling_stiffness": ("Table 1: Kr,p = 0.25 Kn,p Rc^2.", "Kr,p [N m/rad]", [
        ("Kn_p", "particle normal stiffness Kn,p", "N/m", NON_NEGATIVE, ""), "Rc"]),
    "particle_twisting_stiffness": ("Table 1: Kt,p = 0.5 Ks,p Rc^2.", "Kt,p [N m/rad]", [
        ("Ks_p", "particle tangential stiffness Ks,p = Kn,p/xi", "N/m", NON_NEGATIVE, ""), "Rc"]),
    "compression_geometry_factor": ("Eq. 10a: chi_c = C1 exp(C2 m) n^C3 (the printed signs; C2, C3 take "
                                    "either sign).", "chi_c [dimensionless]", [
        "m", "n",
        ("C1", "Eq. 10a's factor (FailureFit.C1)", "", POSITIVE, ""),
        ("C2", "Eq. 10a's exponent of m (FailureFit.C2)", "", FINITE, "finite, either sign"),
        ("C3", "Eq. 10a's exponent of n (FailureFit.C3)", "", FINITE, "finite, either sign")]),
    "compressive_bond_strength": ("Eq. 9a: Rnc = chi_c sigma_c pi (Db/2)^2.", "Rnc [N]", [
        ("chi_c", "compressive geometry factor chi_c (Eq. 10a)", "", POSITIVE, ""),
        ("sigma_c", "bond compressive strength", "Pa", POSITIVE, ""), "Db"]),
    "tensile_bond_strength": ("Eq. 9b: Rnt = chi_t sigma_t pi (Db/2)^2.", "Rnt [N]", [
        ("chi_t", "tensile geometry factor chi_t (Eq. 10b: 1)", "", POSITIVE, ""),
        ("sigma_t", "bond tensile strength", "Pa", POSITIVE, ""), "Db"]),
    "normalized_normal_force": ("fn = (Fn,b + Rnt)/(Rnc + Rnt): 0 at the tension limit, 1 at the compression "
                                "limit (after Eq. 12).", "fn [dimensionless]", [
        ("Fn_b", "the bond's normal force, compression positive", "N", FINITE, "any finite value"),
        "Rnc", "Rnt"]),
    "strength_factor": ("Eq. 12: S = k1 fn + k2 fn [ln(1/fn)]^k3, fn clamped to [0, 1] (S(0) = 0).",
                        "S [dimensionless]", [
        ("fn", "normalized normal force (normalized_normal_force)", "", FINITE,
         "any finite value: clamped to [0, 1]"),
        ("k1", "Eq. 12's linear coefficient (FailureFit.shear[0], ...)", "", NON_NEGATIVE, ""),
        ("k2", "Eq. 12's coefficient of the logarithmic term", "", NON_NEGATIVE, ""),
        ("k3", "Eq. 12's exponent", "", POSITIVE, "")]),
    "shear_bond_strength": ("Eq. 11a: Rs = Ss (Rnc + Rnt).", "Rs [N]", [
        ("Ss", "shear strength factor S (Eq. 12, FailureFit.shear)", "", NON_NEGATIVE, ""), "Rnc", "Rnt"]),
    "rolling_bond_strength": ("Eq. 11b: Rr = Sr (Rnc + Rnt) Db/2.", "Rr [N m]", [
        ("Sr", "rolling strength factor S (Eq. 12, FailureFit.rolling)", "", NON_NEGATIVE, ""), "Rnc", "Rnt", "Db"]),
    "twisting_bond_strength": ("Eq. 11c: Rt = St (Rnc + Rnt) Db/2.", "Rt [N m]", [
        ("St", "twisting strength factor S (Eq. 12, FailureFit.twisting)", "", NON_NEGATIVE, ""), "Rnc", "Rnt",
        "Db"]),
    "bond_size_density": ("Eq. 16 as printed: the density of beta_b, 3/(sqrt(2 pi) w) exp(-9 (beta_b - "
                          "beta_0)^2/(2 w^2)) on [beta_0 - w, beta_0 + w], 0 outside; not renormalized (it "
                          "integrates to 0.9973); w = 0 is a delta at beta_0 (inf there, 0 elsewhere).",
                          "density [dimensionless]", [
        ("beta_b", "the bond size ratio Db/Ds at which it is evaluated", "", FINITE, "any finite value"),
        ("beta_0", "the mean bond size ratio", "", Domain(0, 1, False, True), ""),
        ("w", "the half-width of the window, three standard deviations", "", Domain(0, 1, True, False), "")]),
    "critical_time_step": ("The smallest critical time step of one contact under central differences "
                           "(timestep.hpp: normal, shear + rolling, twisting modes).", "dt [s]", [
        ("Kn", "normal stiffness", "N/m", NON_NEGATIVE, ""),
        ("Ks", "tangential stiffness", "N/m", NON_NEGATIVE, ""),
        ("Kr", "rolling stiffness", "N m/rad", NON_NEGATIVE, ""),
        ("Kt", "twisting stiffness", "N m/rad", NON_NEGATIVE, ""),
        ("mass1", "mass of sphere 1", "kg", POSITIVE, ""),
        ("inertia1", "moment of inertia of sphere 1 (0.4 m R^2: solid)", "kg m^2", POSITIVE, ""),
        ("lever_arm1", "centre of sphere 1 to the contact point, R1 - un/2", "m", NON_NEGATIVE, ""),
        ("mass2", "mass of sphere 2", "kg", POSITIVE, ""),
        ("inertia2", "moment of inertia of sphere 2", "kg m^2", POSITIVE, ""),
        ("lever_arm2", "centre of sphere 2 to the contact point", "m", NON_NEGATIVE, "")]),
}


def _joint_bond_thickness(a):
    return a["r"] <= a["Ds"] / 2, "r", "Ds", "r <= Ds/2 (Eq. 1 ends at the grain's equator)"


def _joint_bond_volume(a):
    return a["Db"] <= a["Ds"], "Db", "Ds", "Db <= Ds (n = Ds/Db >= 1: a bond no wider than the grain)"


# Domains that join two arguments: checked once each argument is in its own.
_JOINT = {"bond_thickness": _joint_bond_thickness, "bond_volume": _joint_bond_volume}


def _arguments(name):
    out = []
    for entry in _SPECS[name][2]:
        out.append((entry, *_SHARED[entry]) if isinstance(entry, str) else entry)
    return out


def _docstring(name):
    summary, result, _ = _SPECS[name]
    arguments = _arguments(name)
    lines = [summary, "", "Arguments (SI units):"]
    for argument, meaning, unit, domain, note in arguments:
        lines.append(f"    {argument}: {meaning} [{unit}], in {domain}" if unit else
                     f"    {argument}: {meaning}, dimensionless, in {domain}")
        if note:
            lines[-1] += f" ({note})"
    joint = _JOINT.get(name)
    if joint:
        _, _, _, rule = joint({a[0]: np.zeros(1) for a in arguments})
        lines.append(f"    and {rule}")
    lines += ["", f"Returns {result}.", "",
              "Vectorized with numpy broadcasting: numbers, lists, tuples (nested: arrays of more dimensions) or "
              "arrays in; a float for scalars, else an array. In float32 when numpy's result type of the arguments "
              "is float32, else float64; each element is the C++ function's, bit for bit. A value outside its "
              "domain (NaN included) raises ValueError naming the argument, the element and the domain; shapes "
              "that do not broadcast raise ValueError naming the two arguments."]
    return "\n".join(lines)


def _where(a, bad):
    index = np.unravel_index(int(np.argmax(bad)), bad.shape)
    return ("[" + ", ".join(str(int(k)) for k in index) + "]" if bad.ndim else ""), index


def make(name, f64, f32):
    """The Python formula `name` over the C++ functions f64 and f32."""
    arguments = _arguments(name)
    signature = inspect.Signature([inspect.Parameter(a[0], inspect.Parameter.POSITIONAL_OR_KEYWORD)
                                   for a in arguments])
    joint = _JOINT.get(name)
    why = {a[0]: a[4] for a in arguments}

    def formula(*args, **kwargs):
        values = signature.bind(*args, **kwargs).arguments  # a TypeError for a missing or unknown argument
        converted = {}
        for argument, value in values.items():
            a = np.asarray(value)
            if a.dtype.kind not in "biuf":
                raise TypeError(f"{name}: {argument} = {value!r}: expected real numbers, got dtype {a.dtype}")
            converted[argument] = a
        # Lists and tuples as the arrays they make; numbers and numpy values as they are, so that numpy's
        # promotion of a Python float beside a float32 array stays float32.
        dtype = np.result_type(*(converted[k] if isinstance(v, (list, tuple)) else v for k, v in values.items()))
        dtype = np.float32 if dtype in (np.float32, np.float16) else np.float64
        arrays = {k: a.astype(dtype, copy=False) for k, a in converted.items()}
        try:
            np.broadcast_shapes(*(a.shape for a in arrays.values()))
        except ValueError:
            names = list(arrays)
            for i, first in enumerate(names):  # the first pair that does not: broadcasting is pairwise
                for second in names[i + 1:]:
                    try:
                        np.broadcast_shapes(arrays[first].shape, arrays[second].shape)
                    except ValueError:
                        raise ValueError(f"{name}: {first} has shape {arrays[first].shape}, {second} "
                                         f"{arrays[second].shape}: they do not broadcast") from None
            raise
        for argument, _, _, domain, _ in arguments:
            a = arrays[argument]
            bad = ~domain.inside(a)
            if bad.any():
                index, where = _where(a, bad)
                raise ValueError(f"{name}: {argument}{index} = {a[where]!s} is outside the formula's domain; "
                                 f"valid range: {domain}" + (f" ({why[argument]})" if why[argument] else ""))
        if joint:
            ok, first, second, rule = joint(arrays)
            bad = ~np.asarray(ok)
            if bad.any():
                index, where = _where(bad, bad)
                a, b = np.broadcast_arrays(arrays[first], arrays[second])
                raise ValueError(f"{name}: {first} = {a[where]!s} with {second} = {b[where]!s}"
                                 + (f" (element {index})" if index else "")
                                 + f" is outside the formula's domain: it needs {rule}")
        return (f32 if dtype == np.float32 else f64)(*arrays.values())

    formula.__name__ = formula.__qualname__ = name
    formula.__module__ = "bondlaw"
    formula.__signature__ = signature
    formula.__doc__ = _docstring(name)
    return formula
