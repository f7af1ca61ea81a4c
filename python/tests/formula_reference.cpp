// The formulas as a C++ host computes them, for the Python module's
// bit-for-bit test: reads lines "function scalar a1 a2 ..." (scalar: 32 or
// 64, arguments as hexadecimal floats), writes each result as a hexadecimal
// float, one line per input line.
#include <bondlaw/bondlaw.hpp>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace {

template <class T>
T evaluate(const std::string& f, const std::vector<T>& a) {
  const auto n = a.size();
  const auto need = [&](std::size_t count) {
    if (n != count) {
      std::cerr << f << ": " << count << " arguments expected, got " << n << "\n";
      std::exit(2);
    }
  };
  if (f == "harmonic_mean_radius") return need(2), bondlaw::harmonic_mean_radius(a[0], a[1]);
  if (f == "bond_volume") return need(3), bondlaw::bond_volume(a[0], a[1], a[2]);
  if (f == "sphere_volume") return need(1), bondlaw::sphere_volume(a[0]);
  if (f == "bond_thickness") return need(3), bondlaw::bond_thickness(a[0], a[1], a[2]);
  if (f == "bond_normal_stiffness") return need(4), bondlaw::bond_normal_stiffness(a[0], a[1], a[2], a[3]);
  if (f == "bond_tangential_stiffness") return need(2), bondlaw::bond_tangential_stiffness(a[0], a[1]);
  if (f == "bond_rolling_stiffness") return need(4), bondlaw::bond_rolling_stiffness(a[0], a[1], a[2], a[3]);
  if (f == "bond_twisting_stiffness") return need(2), bondlaw::bond_twisting_stiffness(a[0], a[1]);
  if (f == "compression_geometry_factor")
    return need(5), bondlaw::compression_geometry_factor(a[0], a[1], a[2], a[3], a[4]);
  if (f == "strength_factor") return need(4), bondlaw::strength_factor(a[0], a[1], a[2], a[3]);
  if (f == "compressive_bond_strength") return need(3), bondlaw::compressive_bond_strength(a[0], a[1], a[2]);
  if (f == "tensile_bond_strength") return need(3), bondlaw::tensile_bond_strength(a[0], a[1], a[2]);
  if (f == "bond_size_density") return need(3), bondlaw::bond_size_density(a[0], a[1], a[2]);
  if (f == "critical_time_step") {
    need(10);
    return bondlaw::critical_time_step(a[0], a[1], a[2], a[3], bondlaw::SphereInertia<T>{a[4], a[5], a[6]},
                                       bondlaw::SphereInertia<T>{a[7], a[8], a[9]})
        .min();
  }
  std::cerr << "unknown function " << f << "\n";
  std::exit(2);
}

}  // namespace

int main() {
  std::string line;
  while (std::getline(std::cin, line)) {
    std::istringstream fields(line);
    std::string f, scalar, token;
    fields >> f >> scalar;
    std::vector<double> d;
    std::vector<float> s;
    while (fields >> token) {
      d.push_back(std::strtod(token.c_str(), nullptr));
      s.push_back(std::strtof(token.c_str(), nullptr));
    }
    const double result = scalar == "32" ? double(evaluate<float>(f, s)) : evaluate<double>(f, d);
    std::printf("%a\n", result);
  }
  return std::fflush(stdout) == 0 ? 0 : 1;
}
