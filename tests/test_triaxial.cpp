// The cemented-sand example at reduced size (slow test): the paper's
// qualitative results, checked. Cementation raises the initial stiffness and
// the peak deviator stress, more bond content raises them further; at
// breakage fn is mostly below 0.25 (Fig. 23) and torsion contributes least
// to coupled failures (Fig. 25). The energy budget closes to 1 %.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <utility>

#ifndef CEMENTED_TRIAXIAL_EXE
#error "CEMENTED_TRIAXIAL_EXE must name the cemented_triaxial executable"
#endif

// Runs `command`, reads its summary lines (content, peak q, initial
// stiffness, ...) into peak and stiffness by content, passes every line (its
// progress on standard error too) to `each`; returns the program's status.
template <class Each>
int run_summary(const std::string& command, std::map<int, double>& peak, std::map<int, double>& stiffness,
                Each&& each) {
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  REQUIRE(pipe);
  char line[1024];
  while (std::fgets(line, sizeof line, pipe)) {
    double content, q, k, residual;
    if (std::sscanf(line, "%lf,%lf,%lf,%lf", &content, &q, &k, &residual) == 4) {
      peak[int(content)] = q;
      stiffness[int(content)] = k;
    }
    each(line);
  }
  return pclose(pipe);
}

TEST_CASE("uncemented < 1 % < 3 %: peak and initial stiffness; breakage statistics as in Figs. 23 and 25") {
  const std::string out = "triaxial_test_output";
  std::system(("mkdir -p " + out).c_str());
  std::map<int, double> peak, stiffness;
  int balances = 0;
  const int status = run_summary(std::string(CEMENTED_TRIAXIAL_EXE) + " --spheres 300 --shear-steps 20000 --out " + out,
                                 peak, stiffness, [&](const char* line) {
    // The energy budget of the shear stage: the walls' work, accounted for to 1 %.
    double e[9];
    if (std::sscanf(line,
                    " energy [J]: boundary=%lf elastic=%lf sliding=%lf rolling=%lf twisting=%lf damping=%lf "
                    "kinetic=%lf released=%lf; relative_residual=%lf",
                    &e[0], &e[1], &e[2], &e[3], &e[4], &e[5], &e[6], &e[7], &e[8]) == 9) {
      ++balances;
      INFO(line);
      CHECK(e[0] > 0);
      for (int i = 2; i < 8; ++i) CHECK(e[i] >= 0);  // dissipated, kinetic and released: never negative here
      CHECK(e[2] > 0.1 * e[0]);                      // the sliders take a good share
      CHECK(std::abs(e[8]) < 0.01);
      const double accounted = e[1] + e[2] + e[3] + e[4] + e[5] + e[6] + e[7];
      CHECK(std::abs((e[0] - accounted) / e[0] - e[8]) < 1e-5);  // the printed residual is the imbalance
    }
  });
  REQUIRE(status == 0);
  REQUIRE(peak.size() == 3);
  CHECK(balances == 3);
  CHECK(peak[0] < peak[1]);
  CHECK(peak[1] < peak[3]);
  CHECK(stiffness[0] < stiffness[1]);
  CHECK(stiffness[1] <= stiffness[3] * 1.2);  // stiffness grows with content (noisy at 300 spheres)

  for (const char* tag : {"1pct", "3pct"}) {
    std::ifstream csv(out + "/breakage_" + tag + ".csv");
    REQUIRE(csv);
    std::string row;
    std::getline(csv, row);
    int all = 0, low_fn = 0;
    double shear = 0, rolling = 0, twisting = 0;
    while (std::getline(csv, row)) {
      std::stringstream ss(row);
      std::string mode, type, cell;
      std::getline(ss, mode, ',');
      std::getline(ss, type, ',');
      double v[5];
      for (double& x : v) {
        std::getline(ss, cell, ',');
        x = std::stod(cell);
      }
      ++all;
      low_fn += v[0] < 0.25;
      if (mode == "coupled") shear += v[1], rolling += v[2], twisting += v[3];
    }
    INFO("content ", tag, ": ", all, " breakages, ", low_fn, " with fn < 0.25");
    REQUIRE(all > 20);
    CHECK(low_fn > 0.9 * all);
    CHECK(twisting < shear);
    CHECK(twisting < rolling);
  }
}

TEST_CASE("results do not depend on the number of OpenMP threads") {
  const std::string base = std::string(CEMENTED_TRIAXIAL_EXE) + " --spheres 200 --shear-steps 2000 --contents 1 --out ";
  std::system("mkdir -p threads_1 threads_2");
  REQUIRE(std::system(("OMP_NUM_THREADS=1 " + base + "threads_1 > /dev/null").c_str()) == 0);
  REQUIRE(std::system(("OMP_NUM_THREADS=2 " + base + "threads_2 > /dev/null").c_str()) == 0);
  for (const char* file : {"/triaxial_1pct.csv", "/breakage_1pct.csv"}) {
    std::ifstream a(std::string("threads_1") + file), b(std::string("threads_2") + file);
    std::stringstream sa, sb;
    sa << a.rdbuf();
    sb << b.rdbuf();
    INFO(file);
    CHECK(sa.str().size() > 100);
    CHECK(sa.str() == sb.str());  // identical: loads are summed in contact order
  }
}

TEST_CASE("unconfined compression (Fig. 17): the cemented sample stands, the uncemented one has ~no strength") {
  const std::string out = "unconfined_test_output";
  std::system(("mkdir -p " + out).c_str());
  std::map<int, double> peak, stiffness;
  const int status = run_summary(std::string(CEMENTED_TRIAXIAL_EXE) + " --spheres 150 --contents 0,1 --test "
                                 "unconfined --shear-steps 8000 --strain 0.03 --out " + out,
                                 peak, stiffness, [](const char*) {});
  REQUIRE(status == 0);
  REQUIRE(peak.size() == 2);
  MESSAGE("unconfined peak q: uncemented " << peak[0] << " kPa, 1 % " << peak[1] << " kPa");
  CHECK(peak[1] > 100);             // the UCS of the cemented sample: hundreds of kPa
  CHECK(peak[0] < 0.1 * peak[1]);   // no cohesion without cement: the seating stress and inertia only
  CHECK(stiffness[1] > 5 * stiffness[0]);
  // The lateral walls do not confine: the volume is not measured (nan in the curve).
  std::ifstream curve(out + "/unconfined_1pct.csv");
  std::string header, first;
  std::getline(curve, header);
  std::getline(curve, first);
  CHECK(header.rfind("axial_strain,q_kPa,volumetric_strain", 0) == 0);
  CHECK(first.find(",nan,") != std::string::npos);
}

TEST_CASE("bonds made unbreakable from a strain (Fig. 22); breakage and dilation rates; bond sizes at snapshots") {
  const std::string out = "unbreakable_test_output";
  std::system(("mkdir -p " + out).c_str());
  const std::string command = std::string(CEMENTED_TRIAXIAL_EXE) +
                              " --spheres 150 --contents 1 --shear-steps 8000 --strain 0.04 --unbreakable-from 1 "
                              "--snapshots 0,2 --out " + out + " > /dev/null";
  REQUIRE(std::system(command.c_str()) == 0);
  std::ifstream breakage(out + "/breakage_1pct.csv");
  std::string line;
  std::getline(breakage, line);
  int before = 0, after = 0;
  while (std::getline(breakage, line)) {
    const double strain = std::stod(line.substr(line.rfind(',', line.rfind(',') - 1) + 1));
    (strain < 0.0101 ? before : after) += 1;
  }
  CHECK(before > 0);  // bonds broke before 1 %
  CHECK(after == 0);  // and none after
  // The curve's rate columns: the breakage rate is the slope of the broken fraction, zero after 1 %.
  std::ifstream curve(out + "/triaxial_1pct.csv");
  std::getline(curve, line);
  CHECK(line.find(",breakage_rate,dilation_rate") != std::string::npos);
  double previous_strain = 0, previous_broken = 0, worst = 0;
  int rows = 0;
  while (std::getline(curve, line)) {
    double v[15];
    REQUIRE(std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf", &v[0], &v[1],
                        &v[2], &v[3], &v[4], &v[5], &v[6], &v[7], &v[8], &v[9], &v[10], &v[11], &v[12], &v[13],
                        &v[14]) == 15);
    if (rows > 0) {
      const double slope = (v[3] - previous_broken) / (v[0] - previous_strain);  // from the printed columns
      worst = std::max(worst, std::abs(v[13] - slope) / (0.05 + 0.01 * std::abs(slope)));
      if (previous_strain > 0.0101) CHECK(v[13] == 0);
    }
    previous_strain = v[0], previous_broken = v[3];
    ++rows;
  }
  CHECK(rows > 30);
  CHECK(worst < 1);  // within the printed rounding of the columns (1e-5 of the fraction over ~1e-3 of strain)
  // beta_b of the intact bonds: within beta_0 +- w at every snapshot, fewer at 2 % than at 0 %.
  std::ifstream sizes(out + "/bond_sizes_1pct.csv");
  std::getline(sizes, line);
  CHECK(line == "axial_strain_percent,beta_b");
  std::map<int, int> count;
  while (std::getline(sizes, line)) {
    double strain, beta;
    REQUIRE(std::sscanf(line.c_str(), "%lf,%lf", &strain, &beta) == 2);
    CHECK(beta > 0.05);
    CHECK(beta < 0.55);
    ++count[int(strain)];
  }
  CHECK(count[0] > count[2]);
  CHECK(count[2] > 0);
}

TEST_CASE("--axial-strain: the shear stage ends at (H0 - H)/H0 = the given %, as the paper's axes") {
  const std::string out = "axial_strain_test_output";
  std::system(("mkdir -p " + out).c_str());
  REQUIRE(std::system((std::string(CEMENTED_TRIAXIAL_EXE) + " --spheres 60 --contents 0 --shear-steps 2000 "
                       "--axial-strain 2.5 --out " + out + " > /dev/null").c_str()) == 0);
  std::ifstream curve(out + "/triaxial_0pct.csv");
  std::string line, last;
  while (std::getline(curve, line)) last = line;
  CHECK(std::stod(last.substr(0, last.find(','))) == doctest::Approx(0.025).epsilon(2e-3));
}

TEST_CASE("--void-ratio: the packing friction found by bisection gives e0 within 0.01; peaks grow with --confining") {
  const std::string out = "void_ratio_test_output";
  std::system(("mkdir -p " + out).c_str());
  const double target = 1.0;  // 150 spheres: e0 in [0.89, 1.18] over packing frictions [0, 1]
  int trials = 0;
  double packed = 0;
  const std::string command = std::string(CEMENTED_TRIAXIAL_EXE) +
                              " --spheres 150 --void-ratio 1.0 --contents 0,1 --confining 50e3,200e3 "
                              "--shear-steps 8000 --strain 0.04 --out " + out + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  REQUIRE(pipe);
  char line[1024];
  while (std::fgets(line, sizeof line, pipe)) {
    double friction, e;
    if (std::sscanf(line, "  packing friction %lf: void ratio %lf", &friction, &e) == 2) ++trials;
    std::sscanf(line, "packed at %*f kPa: void ratio %lf", &packed);
  }
  REQUIRE(pclose(pipe) == 0);
  CHECK(trials >= 3);  // the two ends and at least one bisection
  CHECK(std::abs(packed - target) <= 0.01);
  // summary.csv: the same void ratio on every row; at each content the peak q and the mean stress at the
  // peak grow with the confining stress (Fig. 18's envelopes), p above the confining stress.
  std::ifstream summary(out + "/summary.csv");
  std::string row;
  std::getline(summary, row);
  CHECK(row.find(",file_tag") != std::string::npos);
  std::map<std::pair<int, int>, std::pair<double, double>> peak;  // (content, kPa) -> (q, p)
  while (std::getline(summary, row)) {
    double content, confining, e, q, p;
    int spheres;
    REQUIRE(std::sscanf(row.c_str(), "triaxial,%lf,%lf,%lf,%d,%lf,%*f,%*f,%lf", &content, &confining, &e, &spheres,
                        &q, &p) == 6);
    CHECK(std::abs(e - target) <= 0.01);
    CHECK(p > confining);
    peak[{int(content), int(confining)}] = {q, p};
  }
  REQUIRE(peak.size() == 4);
  for (int content : {0, 1}) {
    CHECK(peak[{content, 200}].first > peak[{content, 50}].first);
    CHECK(peak[{content, 200}].second > peak[{content, 50}].second);
  }
  CHECK(peak[{1, 50}].first > peak[{0, 50}].first);
  // A void ratio the procedure cannot make: an error that says what it can.
  const std::string denser = std::string(CEMENTED_TRIAXIAL_EXE) + " --spheres 60 --void-ratio 0.4 --out " + out +
                             " 2>&1 | grep -q 'the densest sample of 60 spheres this procedure makes'";
  CHECK(std::system(denser.c_str()) == 0);
}
