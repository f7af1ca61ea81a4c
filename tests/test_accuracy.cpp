// Runs bench/accuracy_study and checks the shape of its results: errors that
// shrink with the time step as the integrator's order says, and breakage
// loads and times within their expected bounds.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#ifndef ACCURACY_STUDY_EXE
#error "ACCURACY_STUDY_EXE must name the accuracy_study executable"
#endif

TEST_CASE("error against time step: second order for vibrations, first order for breakage times") {
  std::system("mkdir -p accuracy_test_output");
  REQUIRE(std::system((std::string(ACCURACY_STUDY_EXE) + " accuracy_test_output > /dev/null").c_str()) == 0);
  std::ifstream csv("accuracy_test_output/accuracy.csv");
  REQUIRE(csv);
  std::map<std::string, std::map<double, double>> error;  // "problem/scalar/features" -> fraction -> error
  std::string row;
  std::getline(csv, row);
  while (std::getline(csv, row)) {
    std::stringstream ss(row);
    std::string problem, scalar, features, cell;
    std::getline(ss, problem, ',');
    std::getline(ss, scalar, ',');
    std::getline(ss, features, ',');
    std::getline(ss, cell, ',');
    const double fraction = std::stod(cell);
    std::getline(ss, cell, ',');
    error[problem + "/" + scalar + "/" + features][fraction] = std::stod(cell);
  }
  const auto& rotation = error["b_rotational_vibration/double/full"];
  REQUIRE(rotation.size() == 5);
  // Leapfrog's period error grows like (omega dt)^2: 0.05 -> 0.5 is 100x.
  const double order = std::log(rotation.at(0.5) / rotation.at(0.05)) / std::log(10.0);
  CHECK(order == doctest::Approx(2).epsilon(0.1));
  CHECK(rotation.at(0.05) < 2e-5);
  // The breakage time is resolved to one step: error <= dt / t_break, first order.
  const auto& shear = error["c_shear_to_breakage/double/full"];
  CHECK(shear.at(0.05) < shear.at(0.5));
  CHECK(shear.at(0.9) < 1e-3);
  // Reduced features give the same answers on these problems.
  for (double f : {0.05, 0.1, 0.2, 0.5, 0.9}) {
    CHECK(error["c_shear_to_breakage/double/reduced"].at(f) == doctest::Approx(shear.at(f)).epsilon(1e-6));
    CHECK(error["a_normal_vibration/double/reduced"].at(f) ==
          doctest::Approx(error["a_normal_vibration/double/full"].at(f)).epsilon(1e-6));
  }
  // The chain pulled slowly breaks at Rnt to 1e-5 with a small enough step.
  CHECK(error["d_chain_to_breakage/double/full"].at(0.05) < 1e-5);
}
