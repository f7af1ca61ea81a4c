// Writes the data behind docs/figures/stiffness_vs_slenderness.png and
// docs/figures/failure_envelopes.png (plotted by tools/formula_figures.gp).
// Usage: formula_figures OUTPUT_DIR
#include <bondlaw/bondlaw.hpp>
#include <cmath>
#include <cstdio>
#include <string>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUTPUT_DIR\n", argv[0]);
    return 2;
  }
  const std::string dir = argv[1];
  const double pi = 3.14159265358979323846;

  // Columns: Kn,b/(pi Eb Db) and Kr,b/(pi Eb Db^3), for Eb = Db = 1.
  std::FILE* f = std::fopen((dir + "/stiffness_vs_slenderness.dat").c_str(), "w");
  if (!f) return 1;
  std::fprintf(f, "# m  Kn/(pi Eb Db) for n = 1, 2, 3.448, 10, 100  then Kr/(pi Eb Db^3) for the same n\n");
  const double ns[] = {1, 2, 1 / 0.29, 10, 100};
  for (int i = 0; i <= 200; ++i) {
    const double m = std::pow(10.0, -4 + 5.0 * i / 200);
    std::fprintf(f, "%.6e", m);
    for (double n : ns) std::fprintf(f, " %.8e", bondlaw::bond_normal_stiffness(1.0, 1.0, m, n) / pi);
    for (double n : ns) std::fprintf(f, " %.8e", bondlaw::bond_rolling_stiffness(1.0, 1.0, m, n) / pi);
    std::fprintf(f, "\n");
  }
  std::fclose(f);

  const bondlaw::FailureFit<double> fit;
  f = std::fopen((dir + "/failure_envelopes.dat").c_str(), "w");
  if (!f) return 1;
  std::fprintf(f, "# fn  Ss  Sr  St  (Eq. 12, paper's fit)\n");
  for (int i = 0; i <= 1000; ++i) {
    const double fn = i / 1000.0;
    std::fprintf(f, "%.4f %.8e %.8e %.8e\n", fn, fit->shear(fn), fit->rolling(fn), fit->twisting(fn));
  }
  std::fclose(f);
  return 0;
}
