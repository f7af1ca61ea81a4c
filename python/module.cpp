// The Python module bondlaw._core: the library's formulas (vectorized over
// numpy arrays, float64 and float32), its parameter sets, the contact law's
// one-contact step and its batched step over numpy structure-of-arrays
// columns that the caller owns (no copies), and Section 3's cementation.
// The Python package (python/bondlaw/__init__.py) wraps it.
#include <pybind11/numpy.h>
#include <pybind11/operators.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <bondlaw/bondlaw.hpp>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace py = pybind11;
using namespace pybind11::literals;

// Vec3 <-> a numpy array of 3 numbers (any sequence of 3 going in).
namespace pybind11::detail {
template <class T>
struct type_caster<bondlaw::Vec3<T>> {
  PYBIND11_TYPE_CASTER(bondlaw::Vec3<T>, const_name("Vec3"));
  bool load(handle source, bool) {
    if (!isinstance<sequence>(source) && !isinstance<array>(source)) return false;
    const auto a = py::array_t<double, py::array::forcecast>::ensure(source);
    if (!a || a.ndim() != 1 || a.shape(0) != 3) return false;
    value = {T(a.at(0)), T(a.at(1)), T(a.at(2))};
    return true;
  }
  static handle cast(const bondlaw::Vec3<T>& v, return_value_policy, handle) {
    py::array_t<T> a(3);
    a.mutable_at(0) = v.x;
    a.mutable_at(1) = v.y;
    a.mutable_at(2) = v.z;
    return a.release();
  }
};
}  // namespace pybind11::detail

namespace {

// The field tables name their value types unqualified.
using bondlaw::BondKind;
using bondlaw::BondStrength;
using bondlaw::Vec3;

constexpr bondlaw::Features features = bondlaw::full_model_with_energy;

template <class T>
const char* suffix() {
  return std::is_same_v<T, double> ? "64" : "32";
}
template <class T>
std::string named(const char* base) {
  return std::string(base) + suffix<T>();
}

// ---- formulas: one C++ function, vectorized (double registered first: Python scalars are float64) ----

template <class T>
void def_formulas(py::module_& m) {
  using bondlaw::Vec3;
  m.def("harmonic_mean_radius", py::vectorize([](T R1, T R2) { return bondlaw::harmonic_mean_radius(R1, R2); }),
        "R1"_a, "R2"_a, "R = 2 R1 R2/(R1 + R2) (Table 1) [m]");
  m.def("bond_diameter", py::vectorize([](T beta_b, T Ds) { return bondlaw::bond_diameter(beta_b, Ds); }),
        "beta_b"_a, "Ds"_a, "Eq. 15: Db = beta_b Ds [m]");
  m.def("bond_thickness", py::vectorize([](T r, T Hb, T Ds) { return bondlaw::bond_thickness(r, Hb, Ds); }), "r"_a,
        "Hb"_a, "Ds"_a, "Eq. 1: h(r) [m]");
  m.def("bond_volume", py::vectorize([](T Db, T Hb, T Ds) { return bondlaw::bond_volume(Db, Hb, Ds); }), "Db"_a,
        "Hb"_a, "Ds"_a, "volume of bond material [m^3]");
  m.def("sphere_volume", py::vectorize([](T R) { return bondlaw::sphere_volume(R); }), "R"_a, "4/3 pi R^3 [m^3]");
  m.def("bond_normal_stiffness",
        py::vectorize([](T Eb, T Db, T m_, T n) { return bondlaw::bond_normal_stiffness(Eb, Db, m_, n); }), "Eb"_a,
        "Db"_a, "m"_a, "n"_a, "Eq. 3: Kn,b [N/m]");
  m.def("bond_tangential_stiffness",
        py::vectorize([](T Kn_b, T nu_b) { return bondlaw::bond_tangential_stiffness(Kn_b, nu_b); }), "Kn_b"_a,
        "nu_b"_a, "Eq. 4: Ks,b = Kn,b / (2 (1 + nu_b)) [N/m]");
  m.def("bond_rolling_stiffness",
        py::vectorize([](T Eb, T Db, T m_, T n) { return bondlaw::bond_rolling_stiffness(Eb, Db, m_, n); }), "Eb"_a,
        "Db"_a, "m"_a, "n"_a, "Eq. 7: Kr,b [N m/rad]");
  m.def("bond_twisting_stiffness",
        py::vectorize([](T Kr_b, T nu_b) { return bondlaw::bond_twisting_stiffness(Kr_b, nu_b); }), "Kr_b"_a,
        "nu_b"_a, "Eq. 8: Kt,b [N m/rad]");
  m.def("particle_normal_stiffness", py::vectorize([](T Ep, T R) { return bondlaw::particle_normal_stiffness(Ep, R); }),
        "Ep"_a, "R"_a, "Table 1: Kn,p = 2 Ep R [N/m]");
  m.def("particle_rolling_stiffness",
        py::vectorize([](T Kn_p, T Rc) { return bondlaw::particle_rolling_stiffness(Kn_p, Rc); }), "Kn_p"_a, "Rc"_a,
        "Table 1: Kr,p [N m/rad]");
  m.def("particle_twisting_stiffness",
        py::vectorize([](T Ks_p, T Rc) { return bondlaw::particle_twisting_stiffness(Ks_p, Rc); }), "Ks_p"_a, "Rc"_a,
        "Table 1: Kt,p [N m/rad]");
  m.def("compression_geometry_factor", py::vectorize([](T m_, T n, T C1, T C2, T C3) {
          return bondlaw::compression_geometry_factor(m_, n, C1, C2, C3);
        }),
        "m"_a, "n"_a, "C1"_a, "C2"_a, "C3"_a, "Eq. 10a: chi_c");
  m.def("compressive_bond_strength",
        py::vectorize([](T chi_c, T sigma_c, T Db) { return bondlaw::compressive_bond_strength(chi_c, sigma_c, Db); }),
        "chi_c"_a, "sigma_c"_a, "Db"_a, "Eq. 9a: Rnc [N]");
  m.def("tensile_bond_strength",
        py::vectorize([](T chi_t, T sigma_t, T Db) { return bondlaw::tensile_bond_strength(chi_t, sigma_t, Db); }),
        "chi_t"_a, "sigma_t"_a, "Db"_a, "Eq. 9b: Rnt [N]");
  m.def("normalized_normal_force",
        py::vectorize([](T Fn_b, T Rnc, T Rnt) { return bondlaw::normalized_normal_force(Fn_b, Rnc, Rnt); }),
        "Fn_b"_a, "Rnc"_a, "Rnt"_a, "fn = (Fn,b + Rnt)/(Rnc + Rnt): 0 at the tension limit, 1 at the compression limit");
  m.def("strength_factor", py::vectorize([](T fn, T k1, T k2, T k3) { return bondlaw::strength_factor(fn, k1, k2, k3); }),
        "fn"_a, "k1"_a, "k2"_a, "k3"_a, "Eq. 12: S = k1 fn + k2 fn [ln(1/fn)]^k3, fn clamped to [0, 1]");
  m.def("shear_bond_strength",
        py::vectorize([](T Ss, T Rnc, T Rnt) { return bondlaw::shear_bond_strength(Ss, Rnc, Rnt); }), "Ss"_a, "Rnc"_a,
        "Rnt"_a, "Eq. 11a: Rs = Ss (Rnc + Rnt) [N]");
  m.def("rolling_bond_strength",
        py::vectorize([](T Sr, T Rnc, T Rnt, T Db) { return bondlaw::rolling_bond_strength(Sr, Rnc, Rnt, Db); }),
        "Sr"_a, "Rnc"_a, "Rnt"_a, "Db"_a, "Eq. 11b: Rr = Sr (Rnc + Rnt) Db/2 [N m]");
  m.def("twisting_bond_strength",
        py::vectorize([](T St, T Rnc, T Rnt, T Db) { return bondlaw::twisting_bond_strength(St, Rnc, Rnt, Db); }),
        "St"_a, "Rnc"_a, "Rnt"_a, "Db"_a, "Eq. 11c: Rt = St (Rnc + Rnt) Db/2 [N m]");
  m.def("bond_size_density",
        py::vectorize([](T beta_b, T beta_0, T w) { return bondlaw::bond_size_density(beta_b, beta_0, w); }),
        "beta_b"_a, "beta_0"_a, "w"_a, "Eq. 16: the density of beta_b (as printed, not renormalized)");
  m.def("critical_time_step",
        py::vectorize([](T Kn, T Ks, T Kr, T Kt, T mass1, T inertia1, T arm1, T mass2, T inertia2, T arm2) {
          return bondlaw::critical_time_step(Kn, Ks, Kr, Kt, bondlaw::SphereInertia<T>{mass1, inertia1, arm1},
                                             bondlaw::SphereInertia<T>{mass2, inertia2, arm2})
              .min();
        }),
        "Kn"_a, "Ks"_a, "Kr"_a, "Kt"_a, "mass1"_a, "inertia1"_a, "lever_arm1"_a, "mass2"_a, "inertia2"_a,
        "lever_arm2"_a, "the smallest critical step of one contact, central differences [s]");
}

// ---- parameters (double: the Python objects; the float laws convert) ----

template <class T, class S>
bondlaw::ParticleParameters<T> particle_as(const bondlaw::ParticleParameters<S>& p) {
  const auto& v = p.values();
  return bondlaw::ParticleParameters<T>({T(v.youngs_modulus), T(v.stiffness_ratio), T(v.friction),
                                         T(v.contact_size_factor), T(v.crushing_factor), T(v.density)});
}
template <class T, class S>
bondlaw::BondMaterial<T> material_as(const bondlaw::BondMaterial<S>& p) {
  const auto& v = p.values();
  return bondlaw::BondMaterial<T>({T(v.youngs_modulus), T(v.poisson_ratio), T(v.compressive_strength),
                                   T(v.tensile_strength), T(v.min_slenderness)});
}
template <class T, class S>
bondlaw::EnvelopeFit<T> envelope_as(const bondlaw::EnvelopeFit<S>& e) {
  return {T(e.k1), T(e.k2), T(e.k3)};
}
template <class T, class S>
bondlaw::FailureFit<T> fit_as(const bondlaw::FailureFit<S>& p) {
  const auto& v = p.values();
  return bondlaw::FailureFit<T>({T(v.C1), T(v.C2), T(v.C3), envelope_as<T>(v.shear), envelope_as<T>(v.rolling),
                                 envelope_as<T>(v.twisting)});
}
template <class T, class S>
bondlaw::PostFailureParameters<T> post_failure_as(const bondlaw::PostFailureParameters<S>& p) {
  const auto& v = p.values();
  return bondlaw::PostFailureParameters<T>({T(v.crushed_fn), v.crushed_normal, v.slip_measure, v.shrinking_moments});
}

std::tuple<double, double, double> envelope_tuple(const bondlaw::EnvelopeFit<double>& e) { return {e.k1, e.k2, e.k3}; }
bondlaw::EnvelopeFit<double> envelope_from(const std::tuple<double, double, double>& t) {
  return {std::get<0>(t), std::get<1>(t), std::get<2>(t)};
}

// A field's value in a repr: enumerations by their Python names
// (CrushedNormal.zero_offset), the rest as repr() gives them.
std::string value_text(const py::object& value) {
  const bool enumeration = py::hasattr(py::type::of(value), "__members__");
  return (enumeration ? py::str(value) : py::repr(value)).cast<std::string>();
}

// TypeName(field=value, ...) over the class's properties in definition order
// (a new property shows up by itself): a parameter set's repr is the call
// that makes it.
std::string values_repr(const py::object& self) {
  const py::type type = py::type::of(self);
  const py::object property = py::module_::import("builtins").attr("property");
  std::string text = type.attr("__name__").cast<std::string>() + "(";
  bool first = true;
  for (const auto& [key, attribute] : py::dict(type.attr("__dict__"))) {
    if (!py::isinstance(attribute, property)) continue;
    text += (first ? "" : ", ") + key.cast<std::string>() + "=" + value_text(self.attr(key));
    first = false;
  }
  return text + ")";
}

void def_parameters(py::module_& m) {
  py::enum_<bondlaw::CrushedNormal>(m, "CrushedNormal")
      .value("zero_offset", bondlaw::CrushedNormal::zero_offset)
      .value("continuous", bondlaw::CrushedNormal::continuous);
  py::enum_<bondlaw::SlipMeasure>(m, "SlipMeasure")
      .value("largest_displacement", bondlaw::SlipMeasure::largest_displacement)
      .value("path_length", bondlaw::SlipMeasure::path_length);
  py::enum_<bondlaw::ShrinkingMoments>(m, "ShrinkingMoments")
      .value("scale_with_stiffness", bondlaw::ShrinkingMoments::scale_with_stiffness)
      .value("kept", bondlaw::ShrinkingMoments::kept);

  using Particle = bondlaw::ParticleParameters<double>;
  const Particle::Values p{};
  py::class_<Particle>(m, "ParticleParameters", "Table 1: the unbonded contact (the paper's basic set by default)")
      .def(py::init([](double youngs_modulus, double stiffness_ratio, double friction, double contact_size_factor,
                       double crushing_factor, double density) {
             return Particle(
                 {youngs_modulus, stiffness_ratio, friction, contact_size_factor, crushing_factor, density});
           }),
           py::kw_only(), "youngs_modulus"_a = p.youngs_modulus, "stiffness_ratio"_a = p.stiffness_ratio,
           "friction"_a = p.friction, "contact_size_factor"_a = p.contact_size_factor,
           "crushing_factor"_a = p.crushing_factor, "density"_a = p.density)
      .def_property_readonly("youngs_modulus", [](const Particle& x) { return x->youngs_modulus; })
      .def_property_readonly("stiffness_ratio", [](const Particle& x) { return x->stiffness_ratio; })
      .def_property_readonly("friction", [](const Particle& x) { return x->friction; })
      .def_property_readonly("contact_size_factor", [](const Particle& x) { return x->contact_size_factor; })
      .def_property_readonly("crushing_factor", [](const Particle& x) { return x->crushing_factor; })
      .def_property_readonly("density", [](const Particle& x) { return x->density; })
      .def("__repr__", &values_repr);

  using Material = bondlaw::BondMaterial<double>;
  const Material::Values b{};
  py::class_<Material>(m, "BondMaterial", "Table 2 and Eqs. 3-9: the bond material (basic set by default)")
      .def(py::init([](double youngs_modulus, double poisson_ratio, double compressive_strength,
                       double tensile_strength, double min_slenderness) {
             return Material({youngs_modulus, poisson_ratio, compressive_strength, tensile_strength, min_slenderness});
           }),
           py::kw_only(), "youngs_modulus"_a = b.youngs_modulus, "poisson_ratio"_a = b.poisson_ratio,
           "compressive_strength"_a = b.compressive_strength, "tensile_strength"_a = b.tensile_strength,
           "min_slenderness"_a = b.min_slenderness)
      .def_property_readonly("youngs_modulus", [](const Material& x) { return x->youngs_modulus; })
      .def_property_readonly("poisson_ratio", [](const Material& x) { return x->poisson_ratio; })
      .def_property_readonly("compressive_strength", [](const Material& x) { return x->compressive_strength; })
      .def_property_readonly("tensile_strength", [](const Material& x) { return x->tensile_strength; })
      .def_property_readonly("min_slenderness", [](const Material& x) { return x->min_slenderness; })
      .def("__repr__", &values_repr);

  using Fit = bondlaw::FailureFit<double>;
  const Fit::Values f{};
  py::class_<Fit>(m, "FailureFit", "Eqs. 10a and 12: the fitted envelopes (the paper's values by default)")
      .def(py::init([](double C1, double C2, double C3, std::tuple<double, double, double> shear,
                       std::tuple<double, double, double> rolling, std::tuple<double, double, double> twisting) {
             return Fit({C1, C2, C3, envelope_from(shear), envelope_from(rolling), envelope_from(twisting)});
           }),
           py::kw_only(), "C1"_a = f.C1, "C2"_a = f.C2, "C3"_a = f.C3, "shear"_a = envelope_tuple(f.shear),
           "rolling"_a = envelope_tuple(f.rolling), "twisting"_a = envelope_tuple(f.twisting))
      .def_property_readonly("C1", [](const Fit& x) { return x->C1; })
      .def_property_readonly("C2", [](const Fit& x) { return x->C2; })
      .def_property_readonly("C3", [](const Fit& x) { return x->C3; })
      .def_property_readonly("shear", [](const Fit& x) { return envelope_tuple(x->shear); })
      .def_property_readonly("rolling", [](const Fit& x) { return envelope_tuple(x->rolling); })
      .def_property_readonly("twisting", [](const Fit& x) { return envelope_tuple(x->twisting); })
      .def("__repr__", &values_repr);

  using Post = bondlaw::PostFailureParameters<double>;
  const Post::Values q{};
  py::class_<Post>(m, "PostFailureParameters", "Section 2.5: the post-failure rules and their readings")
      .def(py::init([](double crushed_fn, bondlaw::CrushedNormal crushed_normal, bondlaw::SlipMeasure slip_measure,
                       bondlaw::ShrinkingMoments shrinking_moments) {
             return Post({crushed_fn, crushed_normal, slip_measure, shrinking_moments});
           }),
           py::kw_only(), "crushed_fn"_a = q.crushed_fn, "crushed_normal"_a = q.crushed_normal,
           "slip_measure"_a = q.slip_measure, "shrinking_moments"_a = q.shrinking_moments)
      .def_property_readonly("crushed_fn", [](const Post& x) { return x->crushed_fn; })
      .def_property_readonly("crushed_normal", [](const Post& x) { return x->crushed_normal; })
      .def_property_readonly("slip_measure", [](const Post& x) { return x->slip_measure; })
      .def_property_readonly("shrinking_moments", [](const Post& x) { return x->shrinking_moments; })
      .def("__repr__", &values_repr);
}

// ---- the law's plain types: named fields from the field tables ----

template <class Class, class Visit>
std::string field_repr(const char* name, const Class& object, Visit&& for_each) {
  std::string text = std::string(name) + "(";
  bool first = true;
  const py::object self = py::cast(object);
  for_each([&](const char* field) {
    text += (first ? "" : ", ") + std::string(field) + "=" + value_text(self.attr(field));
    first = false;
  });
  return text + ")";
}

template <class T>
void def_types(py::module_& m) {
  using State = bondlaw::ContactState<T, features>;
  using Bond = bondlaw::BondConstants<T, features>;
  using Kinematics = bondlaw::ContactKinematics<T>;
  using Loads = bondlaw::ContactLoads<T>;
  using Event = bondlaw::BreakageEvent<T, features>;
  using Diagnostics = bondlaw::BreakageDiagnostics<T>;
  using Strength = bondlaw::BondStrength<T>;
  using Result = bondlaw::StepResult<T, features>;
  constexpr bondlaw::Features F = features;

  py::class_<State> state(m, named<T>("State").c_str(), "One contact's state (state.hpp): zero is a fresh contact");
  state.def(py::init<>()).def(py::self == py::self);
#define BONDLAW_PY_FIELD(name, type, enabled, part, change) \
  if constexpr (enabled) state.def_readwrite(#name, &State::name);
  BONDLAW_CONTACT_STATE_FIELDS(BONDLAW_PY_FIELD)
#undef BONDLAW_PY_FIELD
  state.def("__repr__", [](const State& s) {
    return field_repr("State", s, [&](auto&& each) {
      bondlaw::for_each_state_field([&](const char* field, const auto&) { each(field); }, s);
    });
  });
  state.def("copy", [](const State& s) { return s; });

  py::class_<Strength>(m, named<T>("BondStrength").c_str(), "Eqs. 9-11 of one bond")
      .def("__repr__",
           [](const Strength& x) {
             return "BondStrength(Rnc=" + py::repr(py::float_(x.Rnc)).cast<std::string>() +
                    ", Rnt=" + py::repr(py::float_(x.Rnt)).cast<std::string>() + ")";
           })
      .def_readonly("Rnc", &Strength::Rnc)
      .def_readonly("Rnt", &Strength::Rnt)
      .def_readonly("inv_normal_range", &Strength::inv_normal_range)
      .def_readonly("inv_moment_range", &Strength::inv_moment_range);

  py::class_<Bond> bond(m, named<T>("Bond").c_str(), "One bond's constants (bond.hpp), built by make_bond");
  bond.def(py::init<>()).def(py::self == py::self);
#define BONDLAW_PY_FIELD(name, type, enabled, initial) \
  if constexpr (enabled) bond.def_readonly(#name, &Bond::name);
  BONDLAW_BOND_CONSTANT_FIELDS(BONDLAW_PY_FIELD)
#undef BONDLAW_PY_FIELD
  bond.def("__repr__", [](const Bond& b) {
    return field_repr("Bond", b, [&](auto&& each) {
      bondlaw::for_each_bond_field([&](const char* field, const auto&) { each(field); }, b);
    });
  });

  py::class_<Kinematics> kinematics(m, named<T>("Kinematics").c_str(), "One step's inputs of a contact");
  kinematics.def(py::init<>());
#define BONDLAW_PY_FIELD(name, type, kept) kinematics.def_readwrite(#name, &Kinematics::name);
  BONDLAW_KINEMATICS_FIELDS(BONDLAW_PY_FIELD)
#undef BONDLAW_PY_FIELD
  kinematics.def_readwrite("dt", &Kinematics::dt);
  kinematics.def("__repr__", &values_repr);

  py::class_<Loads> loads(m, named<T>("Loads").c_str(), "What sphere 1 exerts on sphere 2");
  loads.def(py::init<>());
#define BONDLAW_PY_FIELD(name, type, kept) loads.def_readwrite(#name, &Loads::name);
  BONDLAW_LOADS_FIELDS(BONDLAW_PY_FIELD)
#undef BONDLAW_PY_FIELD
  loads.def("__repr__", &values_repr);

  py::class_<Diagnostics>(m, named<T>("BreakageDiagnostics").c_str())
      .def_readonly("fs2", &Diagnostics::fs2)
      .def_readonly("fr2", &Diagnostics::fr2)
      .def_readonly("ft2", &Diagnostics::ft2)
      .def_readonly("normal_force", &Diagnostics::normal_force)
      .def_readonly("shear_force", &Diagnostics::shear_force)
      .def_readonly("rolling_moment", &Diagnostics::rolling_moment)
      .def_readonly("twisting_moment", &Diagnostics::twisting_moment)
      .def("__repr__", &values_repr);
  py::class_<Event>(m, named<T>("BreakageEvent").c_str())
      .def_readonly("mode", &Event::mode)
      .def_readonly("kind", &Event::kind)
      .def_readonly("fn", &Event::fn)
      .def_readonly("diagnostics", &Event::diagnostics)
      .def_readonly("released_energy", &Event::released_energy)
      .def_property_readonly("occurred", &Event::occurred)
      .def("__bool__", &Event::occurred)
      .def("__repr__", &values_repr);
  py::class_<Result>(m, named<T>("StepResult").c_str())
      .def_readonly("state", &Result::state)
      .def_readonly("loads", &Result::loads)
      .def_readonly("event", &Result::event)
      .def("__repr__", &values_repr);
  (void)F;

  m.def(named<T>("contact_kinematics").c_str(), &bondlaw::checked_contact_kinematics<T>, "x1"_a, "v1"_a, "w1"_a, "R1"_a, "x2"_a, "v2"_a, "w2"_a,
        "R2"_a, "dt"_a, "A contact's kinematics from two spheres (kinematics.hpp), checked: a non-finite input, a radius or dt not in (0, inf) or coincident centres raise ValueError");
}

// ---- batched: the caller's numpy columns, checked and bound in place ----

template <class P>
P* column_pointer(const py::object& owner, const std::string& where, std::size_t count, py::ssize_t rows) {
  using Scalar = std::remove_const_t<P>;
  if (!py::isinstance<py::array>(owner))
    throw py::type_error(where + ": expected a numpy array, got " + py::repr(py::type::of(owner)).cast<std::string>());
  auto a = py::reinterpret_borrow<py::array>(owner);
  const auto want = py::dtype::of<Scalar>();
  const bool shape_ok = rows == 0 ? (a.ndim() == 1 && std::size_t(a.shape(0)) == count)
                                  : (a.ndim() == 2 && a.shape(0) == rows && std::size_t(a.shape(1)) == count);
  const bool writeable = std::is_const_v<P> || a.writeable();
  if (!a.dtype().is(want) || !shape_ok || !(a.flags() & py::array::c_style) || !writeable)
    throw py::value_error(where + ": expected a " + std::string(std::is_const_v<P> ? "" : "writeable ") + "C-contiguous " +
                          py::str(py::handle(want)).cast<std::string>() + " array of shape " +
                          (rows == 0 ? "(" + std::to_string(count) + ",)"
                                     : "(" + std::to_string(rows) + ", " + std::to_string(count) + ")") +
                          ", got " + py::str(py::handle(a.dtype())).cast<std::string>() + " " +
                          py::str(py::cast(std::vector<py::ssize_t>(a.shape(), a.shape() + a.ndim()))).cast<std::string>() +
                          (a.flags() & py::array::c_style ? "" : " (not C-contiguous)") +
                          (writeable ? "" : " (read-only)") + ": no copy is made, so it must be this exact layout");
  if constexpr (std::is_const_v<P>)
    return static_cast<P*>(a.data());
  else
    return static_cast<P*>(a.mutable_data());
}

// The arrays a batched call has bound. step_batch holds them until it has the
// GIL back: another thread may drop them while it steps them without it.
using Held = std::vector<py::object>;

// A byte column holds an enumeration or a flag: any other byte is refused
// before the step reads it (one pass over the column; the GIL held).
template <class V>
void check_bytes(const std::uint8_t* p, std::size_t count, const std::string& where) {
  constexpr auto limit = std::uint8_t(bondlaw::largest_byte_value<V>());
  std::uint8_t largest = 0;
  for (std::size_t i = 0; i < count; ++i) largest = std::max(largest, p[i]);  // no early exit: it vectorizes
  if (largest <= limit) return;
  const std::uint8_t* bad = std::find_if(p, p + count, [](std::uint8_t b) { return b > limit; });
  std::string meaning = "a flag must be 0 or 1";
  if constexpr (std::is_same_v<V, BondKind>) {
    meaning = "not a BondKind (";
    for (int b = 0; b <= limit; ++b)
      meaning += (b ? ", " : "") + std::to_string(b) + " " + bondlaw::to_string(BondKind(b));
    meaning += ")";
  }
  throw py::value_error(where + "[" + std::to_string(bad - p) + "] = " + std::to_string(*bad) + ": " + meaning);
}

// Binds one field's column pointer(s) to the array `group.<name>` (V: the
// field's value type) and holds the array in `held`.
template <class V, class Pointer>
void bind_field(Pointer& pointer, const py::object& group, const char* group_name, const char* name, std::size_t count,
                Held& held) {
  const std::string where = std::string(group_name) + "." + name;
  const py::object column = group.attr(name);
  if constexpr (std::is_pointer_v<Pointer>) {
    pointer = column_pointer<std::remove_pointer_t<Pointer>>(column, where, count, 0);
    if constexpr (std::is_enum_v<V> || std::is_same_v<V, bool>) check_bytes<V>(pointer, count, where);
  } else {  // std::array of pointers: one row each
    using Element = std::remove_pointer_t<typename Pointer::value_type>;
    Element* base = column_pointer<Element>(column, where, count, py::ssize_t(pointer.size()));
    for (std::size_t r = 0; r < pointer.size(); ++r) pointer[r] = base + r * count;
  }
  held.push_back(column);
}

template <class T>
bondlaw::ContactView<T, features> contact_view(const py::object& contacts, std::size_t count, Held& held) {
  bondlaw::ContactView<T, features> v;
  v.size = count;
  const py::object state = contacts.attr("state"), bond = contacts.attr("bond");
  constexpr bondlaw::Features F = features;
#define BONDLAW_PY_BIND(name, type, enabled, part, change) \
  if constexpr (enabled) bind_field<type>(v.states.name, state, "contacts.state", #name, count, held);
  BONDLAW_CONTACT_STATE_FIELDS(BONDLAW_PY_BIND)
#undef BONDLAW_PY_BIND
#define BONDLAW_PY_BIND(name, type, enabled, initial) \
  if constexpr (enabled) bind_field<type>(v.bonds.name, bond, "contacts.bond", #name, count, held);
  BONDLAW_BOND_CONSTANT_FIELDS(BONDLAW_PY_BIND)
#undef BONDLAW_PY_BIND
  (void)F;
  return v;
}

template <class T>
bondlaw::KinematicsView<T> kinematics_view(const py::object& kinematics, std::size_t count, Held& held) {
  bondlaw::KinematicsView<T> v;
#define BONDLAW_PY_BIND(name, type, kept) bind_field<type>(v.name, kinematics, "kinematics", #name, count, held);
  BONDLAW_KINEMATICS_FIELDS(BONDLAW_PY_BIND)
#undef BONDLAW_PY_BIND
  v.size = count;
  const double dt = kinematics.attr("dt").cast<double>();
  if (!(dt > 0) || !std::isfinite(dt))
    throw py::value_error("kinematics.dt = " + std::to_string(dt) + " s: must be finite and > 0");
  v.dt = T(dt);
  return v;
}

template <class T>
bondlaw::LoadsView<T> loads_view(const py::object& loads, std::size_t count, Held& held) {
  bondlaw::LoadsView<T> v;
  v.size = count;
#define BONDLAW_PY_BIND(name, type, kept) bind_field<type>(v.name, loads, "loads", #name, count, held);
  BONDLAW_LOADS_FIELDS(BONDLAW_PY_BIND)
#undef BONDLAW_PY_BIND
  return v;
}

// The column layout the Python side allocates: (group, name, rows (0: a vector), dtype).
template <class T>
py::list layout() {
  py::list out;
  const auto add = [&](const char* group, const char* name, auto pointer) {
    using Pointer = decltype(pointer);
    if constexpr (std::is_pointer_v<Pointer>)
      out.append(py::make_tuple(group, name, 0, py::dtype::of<std::remove_pointer_t<Pointer>>()));
    else
      out.append(py::make_tuple(group, name, int(pointer.size()),
                                py::dtype::of<std::remove_pointer_t<typename Pointer::value_type>>()));
  };
  constexpr bondlaw::Features F = features;
#define BONDLAW_PY_LAYOUT(name, type, enabled, part, change) \
  if constexpr (enabled) add("state", #name, bondlaw::detail::ColumnPointer<type, T>{});
  BONDLAW_CONTACT_STATE_FIELDS(BONDLAW_PY_LAYOUT)
#undef BONDLAW_PY_LAYOUT
#define BONDLAW_PY_LAYOUT(name, type, enabled, initial) \
  if constexpr (enabled) add("bond", #name, bondlaw::detail::ColumnPointer<type, T>{});
  BONDLAW_BOND_CONSTANT_FIELDS(BONDLAW_PY_LAYOUT)
#undef BONDLAW_PY_LAYOUT
#define BONDLAW_PY_LAYOUT(name, type, kept) add("kinematics", #name, bondlaw::detail::ColumnPointer<type, T>{});
  BONDLAW_KINEMATICS_FIELDS(BONDLAW_PY_LAYOUT)
#undef BONDLAW_PY_LAYOUT
#define BONDLAW_PY_LAYOUT(name, type, kept) add("loads", #name, bondlaw::detail::ColumnPointer<type, T>{});
  BONDLAW_LOADS_FIELDS(BONDLAW_PY_LAYOUT)
#undef BONDLAW_PY_LAYOUT
  (void)F;
  return out;
}

// One breakage event of a batched step: a row of the structured array it
// returns (its numpy dtype derives from this struct: PYBIND11_NUMPY_DTYPE below).
struct EventRecord {
  std::int64_t index;
  std::uint8_t mode, kind;
  double fn, fs2, fr2, ft2, normal_force, released_energy;
};

py::dtype event_dtype() { return py::dtype::of<EventRecord>(); }

template <class T>
py::array step_batch(const bondlaw::ContactLaw<T, features>& law, const py::object& contacts,
                     const py::object& kinematics, const py::object& loads) {
  const auto count = contacts.attr("size").cast<std::size_t>();
  if (kinematics.attr("size").cast<std::size_t>() != count || loads.attr("size").cast<std::size_t>() != count)
    throw py::value_error("step_batch: contacts, kinematics and loads must hold as many contacts (" +
                          std::to_string(count) + ", " + std::to_string(kinematics.attr("size").cast<std::size_t>()) +
                          ", " + std::to_string(loads.attr("size").cast<std::size_t>()) + ")");
  Held held;  // destroyed last, with the GIL held
  held.reserve(64);
  const auto c = contact_view<T>(contacts, count, held);
  const auto k = kinematics_view<T>(kinematics, count, held);
  const auto l = loads_view<T>(loads, count, held);
  held.push_back(contacts.attr("flags"));
  std::uint8_t* flags = column_pointer<std::uint8_t>(held.back(), "contacts.flags", count, 0);
  std::vector<EventRecord> events;
  {
    py::gil_scoped_release release;
    bondlaw::step_batch(law, c, k, l, flags, [&](std::size_t i, const auto& e) {
      events.push_back({std::int64_t(i), std::uint8_t(e.mode), std::uint8_t(e.kind), double(e.fn),
                        double(e.diagnostics.fs2), double(e.diagnostics.fr2), double(e.diagnostics.ft2),
                        double(e.diagnostics.normal_force), double(e.released_energy)});
    });
  }
  py::array_t<EventRecord> out(static_cast<py::ssize_t>(events.size()));
  std::copy(events.begin(), events.end(), out.mutable_data());
  return out;
}

// The same loop in C++ alone, for the side-by-side benchmark: `steps` batched
// steps of `count` contacts in the library's own ContactArrays, a pulled
// parallel bond each (the scene of bench_step's step/batch). Returns seconds.
template <class T>
double time_step_batch_cpp(const bondlaw::ContactLaw<T, features>& law, std::size_t count, int steps) {
  bondlaw::ContactArrays<T, features> contacts(count);
  bondlaw::KinematicsArrays<T> kinematics(count);
  bondlaw::LoadArrays<T> loads(count);
  std::vector<std::uint8_t> flags(count);
  const T R = T(1e-4);
  const auto bond = law.make_bond(R, R, T(0.29) * T(2) * R, T(0));
  for (std::size_t i = 0; i < count; ++i) {
    contacts.set_state(i, law.form_bond({}, bond, T(0)));
    contacts.set_bond(i, bond);
    bondlaw::ContactKinematics<T> k;
    k.normal = {0, 0, 1};
    k.overlap = T(1e-9) * T(i % 7);
    k.contact_velocity = {T(1e-4), T(-2e-4), T(1e-5)};
    k.relative_angular_velocity = {T(0.1), T(-0.2), T(0.05)};
    k.radius1 = k.radius2 = R;
    k.dt = T(1e-8);
    kinematics.set(i, k);
  }
  py::gil_scoped_release release;
  const auto start = std::chrono::steady_clock::now();
  for (int s = 0; s < steps; ++s) bondlaw::step_batch(law, contacts.view(), kinematics.view(), loads.view(), flags.data());
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

template <class T>
void def_law(py::module_& m) {
  using Law = bondlaw::ContactLaw<T, features>;
  using State = typename Law::State;
  using Bond = typename Law::Bond;
  py::class_<Law>(m, named<T>("ContactLaw").c_str(), "The contact law (contact.hpp), full model with energy accounting")
      .def(py::init([](const bondlaw::ParticleParameters<double>& particle, const bondlaw::BondMaterial<double>& material,
                       const bondlaw::FailureFit<double>& fit, const bondlaw::PostFailureParameters<double>& post) {
             return Law(particle_as<T>(particle), material_as<T>(material), fit_as<T>(fit), post_failure_as<T>(post));
           }),
           "particle"_a = bondlaw::ParticleParameters<double>{}, "material"_a = bondlaw::BondMaterial<double>{},
           "fit"_a = bondlaw::FailureFit<double>{}, "post_failure"_a = bondlaw::PostFailureParameters<double>{})
      .def_property_readonly("particle", [](const Law& law) { return particle_as<double>(law.particle()); })
      .def_property_readonly("material", [](const Law& law) { return material_as<double>(law.material()); })
      .def_property_readonly("fit", [](const Law& law) { return fit_as<double>(law.fit()); })
      .def_property_readonly("post_failure",
                             [](const Law& law) { return post_failure_as<double>(law.post_failure()); })
      .def("__repr__", &values_repr)
      .def("make_bond", &Law::make_bond, "R1"_a, "R2"_a, "Db"_a, "Hb"_a, "breakable"_a = true,
           "One bond's constants: Db = bond diameter, Hb = gap (0: parallel, > 0: serial) [m]")
      .def("make_bond_from_ratio", &Law::make_bond_from_ratio, "R1"_a, "R2"_a, "beta_b"_a, "Hb"_a,
           "breakable"_a = true, "make_bond with Db = beta_b Ds (Eq. 15)")
      .def("form_bond", &Law::form_bond, "before"_a, "bond"_a, "overlap"_a,
           "The state once the bond forms at this overlap (its springs unloaded there)")
      .def(
          "step",
          [](const Law& law, const State& s, const std::optional<Bond>& bond, const bondlaw::ContactKinematics<T>& k) {
            return bond ? law.step(s, *bond, k) : law.step(s, k);
          },
          "state"_a, "bond"_a, "kinematics"_a, "One contact-step (bond None: an unbonded contact): state, loads, event")
      .def(
          "elastic_energy",
          [](const Law& law, const State& s, const std::optional<Bond>& bond, T overlap, T R1, T R2) {
            return law.elastic_energy(s, bond ? &*bond : nullptr, overlap, R1, R2).total();
          },
          "state"_a, "bond"_a, "overlap"_a, "R1"_a, "R2"_a, "The elastic energy the contact holds [J]")
      .def(
          "critical_time_step",
          [](const Law& law, const State& s, const std::optional<Bond>& bond, T overlap, T R1, T R2) {
            const T rho = law.particle()->density;
            return law
                .critical_time_step(s, bond ? &*bond : nullptr, overlap, bondlaw::solid_sphere(R1, rho),
                                    bondlaw::solid_sphere(R2, rho))
                .min();
          },
          "state"_a, "bond"_a, "overlap"_a, "R1"_a, "R2"_a,
          "The contact's smallest critical step for solid spheres of the particle density [s]")
      .def("step_batch", &step_batch<T>, "contacts"_a, "kinematics"_a, "loads"_a,
           "Steps every contact of the Contacts columns once, in place (no copies); returns the breakage events")
      .def("_time_step_batch_cpp", &time_step_batch_cpp<T>, "count"_a, "steps"_a);
}

// ---- Section 3 ----

template <class T>
void def_cementation(py::module_& m) {
  using Ids = py::array_t<std::uint64_t, py::array::forcecast>;
  using Numbers = py::array_t<T, py::array::forcecast>;
  const auto pairs_from = [](const Ids& sphere1, const Ids& sphere2, const Numbers& radius1, const Numbers& radius2,
                             const Numbers& gap) {
    const auto n = std::size_t(sphere1.size());
    if (std::size_t(sphere2.size()) != n || std::size_t(radius1.size()) != n || std::size_t(radius2.size()) != n ||
        std::size_t(gap.size()) != n)
      throw py::value_error("cementation: sphere1, sphere2, radius1, radius2 and gap must have one value per pair");
    std::vector<bondlaw::CandidatePair<T>> pairs(n);
    for (std::size_t k = 0; k < n; ++k)
      pairs[k] = {sphere1.data()[k], sphere2.data()[k], radius1.data()[k], radius2.data()[k], gap.data()[k]};
    return pairs;
  };
  m.def(
      "cement_pairs",
      [pairs_from](const Ids& sphere1, const Ids& sphere2, const Numbers& radius1, const Numbers& radius2,
                   const Numbers& gap, T beta_0, T w, T m0, T defects, std::uint64_t seed) {
        const bondlaw::CementationParameters<T> c({beta_0, w, m0, defects, seed});
        const auto pairs = pairs_from(sphere1, sphere2, radius1, radius2, gap);
        py::array_t<bool> bonded(py::ssize_t(pairs.size()));
        py::array_t<T> beta_b(py::ssize_t(pairs.size())), Db(py::ssize_t(pairs.size())), Hb(py::ssize_t(pairs.size())),
            volume(py::ssize_t(pairs.size()));
        for (std::size_t k = 0; k < pairs.size(); ++k) {
          const auto site = bondlaw::cement_pair(c, pairs[k]);
          bonded.mutable_data()[k] = site.bonded;
          beta_b.mutable_data()[k] = site.beta_b;
          Db.mutable_data()[k] = site.Db;
          Hb.mutable_data()[k] = site.Hb;
          volume.mutable_data()[k] = site.volume;
        }
        return py::dict("bonded"_a = bonded, "beta_b"_a = beta_b, "Db"_a = Db, "Hb"_a = Hb, "volume"_a = volume);
      },
      "sphere1"_a, "sphere2"_a, "radius1"_a, "radius2"_a, "gap"_a, py::kw_only(), "beta_0"_a = T(0.29), "w"_a = T(0.2),
      "m0"_a = T(0.1), "defects"_a = T(0), "seed"_a = std::uint64_t(1),
      "Section 3 (cementation.hpp): which candidate pairs get a bond and its Db, Hb, volume");
  m.def(
      "beta0_for_content",
      [pairs_from](T content, const Ids& sphere1, const Ids& sphere2, const Numbers& radius1,
                   const Numbers& radius2, const Numbers& gap, T solids_volume, T w, T m0, T defects,
                   std::uint64_t seed) {
        typename bondlaw::CementationParameters<T>::Values v{T(0.29), w, m0, defects, seed};
        return bondlaw::bond_size_for_content(content, v, pairs_from(sphere1, sphere2, radius1, radius2, gap),
                                              solids_volume);
      },
      "content"_a, "sphere1"_a, "sphere2"_a, "radius1"_a, "radius2"_a, "gap"_a, "solids_volume"_a, py::kw_only(),
      "w"_a = T(0.2), "m0"_a = T(0.1), "defects"_a = T(0), "seed"_a = std::uint64_t(1),
      "beta_0 giving the bond content Vb/Vs (a fraction), by bisection (bond_size_for_content)");
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "bondlaw: the bonded contact model of Shen, Jiang & Thornton (2016), C++ core";
  PYBIND11_NUMPY_DTYPE(EventRecord, index, mode, kind, fn, fs2, fr2, ft2, normal_force, released_energy);
  py::enum_<bondlaw::FailureMode>(m, "FailureMode")
      .value("intact", bondlaw::FailureMode::intact)
      .value("compression", bondlaw::FailureMode::compression)
      .value("tension", bondlaw::FailureMode::tension)
      .value("coupled", bondlaw::FailureMode::coupled);
  py::enum_<bondlaw::BondKind>(m, "BondKind")
      .value("none", bondlaw::BondKind::none)
      .value("parallel", bondlaw::BondKind::parallel)
      .value("serial", bondlaw::BondKind::serial);
  // The formulas in float64 and float32; the package picks one by numpy's result type of the arguments.
  py::module_ f64 = m.def_submodule("f64", "the formulas in float64"), f32 = m.def_submodule("f32", "in float32");
  def_formulas<double>(f64);
  def_formulas<float>(f32);
  def_parameters(m);
  def_types<double>(m);
  def_types<float>(m);
  def_law<double>(m);
  def_law<float>(m);
  def_cementation<double>(m);
  m.def("layout64", &layout<double>, "The batched columns: (group, field, rows (0: a vector), dtype)");
  m.def("layout32", &layout<float>);
  m.def("event_dtype", &event_dtype);
  m.def(
      "bond_size_samples",
      [](double beta_0, double w, std::size_t count, std::uint64_t seed) {
        bondlaw::BondSizeSampler<double> sampler(beta_0, w);
        std::mt19937_64 generator(seed);
        py::array_t<double> out(static_cast<py::ssize_t>(count));
        for (std::size_t k = 0; k < count; ++k) out.mutable_data()[k] = sampler(generator);
        return out;
      },
      "beta_0"_a, "w"_a, "count"_a, "seed"_a = std::uint64_t(1),
      "Draws from Eq. 16's truncated normal (BondSizeSampler, std::mt19937_64(seed))");
  m.def(
      "pair_standard_normal",
      py::vectorize([](std::uint64_t seed, std::uint64_t sphere1, std::uint64_t sphere2) {
        return bondlaw::pair_standard_normal(seed, sphere1, sphere2);
      }),
      "seed"_a, "sphere1"_a, "sphere2"_a, "A pair's truncated standard-normal draw (cementation.hpp)");
  m.attr("layout_tag64") = bondlaw::layout_tag<double, features>();
}
