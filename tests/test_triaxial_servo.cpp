// The lateral walls hold the confining stress (examples/dem's servo,
// proportional-integral): every row of the shear stage after its first
// 0.1 % of axial strain has sigma_x and sigma_y (the mean stress on each
// lateral axis's two walls) within 1 % of the target, on 300 spheres,
// cemented (1 % at 100 kPa) and uncemented (50 kPa). The servo before it
// (proportional, --servo proportional) fails the same check (5-12 % off).
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#ifndef CEMENTED_TRIAXIAL_EXE
#error "CEMENTED_TRIAXIAL_EXE must name the cemented_triaxial executable"
#endif

namespace {

struct Worst {
  double x = 0, y = 0, mean = 0;  // the largest |sigma / target - 1| after the settling window
  int rows = 0;
  double q_mismatch = 0;  // the largest |q - (sigma_z - (sigma_x + sigma_y) / 2)| [kPa]
};

// Runs one test and reads its curve by column name.
Worst run(const std::string& servo, const std::string& content, double confining_kPa) {
  const std::string out = "servo_test_" + servo + "_" + content;
  std::system(("mkdir -p " + out).c_str());
  const std::string command = std::string(CEMENTED_TRIAXIAL_EXE) + " --spheres 300 --contents " + content +
                              " --confining " + std::to_string(confining_kPa * 1e3) +
                              " --strain 0.04 --shear-steps 20000 --servo " + servo + " --out " + out + " > " + out +
                              "/log.txt 2>&1";
  REQUIRE(std::system(command.c_str()) == 0);
  std::ifstream curve(out + "/triaxial_" + content + "pct.csv");
  std::string line, cell;
  REQUIRE(std::getline(curve, line));
  std::map<std::string, std::size_t> column;
  {
    std::stringstream header(line);
    for (std::size_t i = 0; std::getline(header, cell, ','); ++i) column[cell] = i;
  }
  for (const char* name : {"axial_strain", "q_kPa", "sigma_x_kPa", "sigma_y_kPa", "sigma_z_kPa"})
    REQUIRE_MESSAGE(column.count(name) == 1, name);
  Worst w;
  while (std::getline(curve, line)) {
    std::vector<double> v;
    std::stringstream row(line);
    while (std::getline(row, cell, ',')) v.push_back(std::stod(cell));
    REQUIRE(v.size() == column.size());
    const double sx = v[column["sigma_x_kPa"]], sy = v[column["sigma_y_kPa"]], sz = v[column["sigma_z_kPa"]];
    w.q_mismatch = std::max(w.q_mismatch, std::abs(v[column["q_kPa"]] - (sz - 0.5 * (sx + sy))));
    if (v[column["axial_strain"]] < 0.001) continue;  // the settling window: the first 0.1 % axial strain
    ++w.rows;
    w.x = std::max(w.x, std::abs(sx / confining_kPa - 1));
    w.y = std::max(w.y, std::abs(sy / confining_kPa - 1));
    w.mean = std::max(w.mean, std::abs(0.5 * (sx + sy) / confining_kPa - 1));
  }
  MESSAGE(servo << " servo, " << content << " % at " << confining_kPa << " kPa: worst lateral stress error x "
                << 100 * w.x << " %, y " << 100 * w.y << " %, their mean " << 100 * w.mean << " % over " << w.rows
                << " rows");
  CHECK(w.rows > 90);              // 0.04 of strain, a row every 200 steps
  CHECK(w.q_mismatch < 1e-3);      // the columns are q's stresses (printed to 1e-4 kPa)
  return w;
}

}  // namespace

TEST_CASE("the lateral walls hold sigma_3 within 1 % through the shear stage (300 spheres)") {
  for (const auto& [content, confining] : {std::pair<std::string, double>{"1", 100}, {"0", 50}}) {
    const Worst pi = run("pi", content, confining);
    CHECK(pi.x < 0.01);
    CHECK(pi.y < 0.01);
    CHECK(pi.mean < 0.01);
    const Worst proportional = run("proportional", content, confining);  // the check can fail: it did
    CHECK(proportional.mean > 0.02);
  }
}
