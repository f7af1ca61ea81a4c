// Writes the data behind docs/figures/stiffness_vs_slenderness.png and
// docs/figures/failure_envelopes.png (plotted by tools/formula_figures.gp).
// Usage: formula_figures OUTPUT_DIR
#include <bondlaw/bondlaw.hpp>
#include <cmath>
#include <string>

#include "cli/options.hpp"
#include "cli/output.hpp"

namespace {

int write_figure_data(const std::string& dir) {
  cli::require_writable_directory(dir);
  const double pi = 3.14159265358979323846;

  // Columns: Kn,b/(pi Eb Db) and Kr,b/(pi Eb Db^3), for Eb = Db = 1.
  cli::OutputFile stiffness(dir + "/stiffness_vs_slenderness.dat");
  stiffness.print("# m  Kn/(pi Eb Db) for n = 1, 2, 3.448, 10, 100  then Kr/(pi Eb Db^3) for the same n\n");
  const double ns[] = {1, 2, 1 / 0.29, 10, 100};
  for (int i = 0; i <= 200; ++i) {
    const double m = std::pow(10.0, -4 + 5.0 * i / 200);
    stiffness.print("%.6e", m);
    for (double n : ns) stiffness.print(" %.8e", bondlaw::bond_normal_stiffness(1.0, 1.0, m, n) / pi);
    for (double n : ns) stiffness.print(" %.8e", bondlaw::bond_rolling_stiffness(1.0, 1.0, m, n) / pi);
    stiffness.print("\n");
  }
  stiffness.close();

  const bondlaw::FailureFit<double> fit;
  cli::OutputFile envelopes(dir + "/failure_envelopes.dat");
  envelopes.print("# fn  Ss  Sr  St  (Eq. 12, paper's fit)\n");
  for (int i = 0; i <= 1000; ++i) {
    const double fn = i / 1000.0;
    envelopes.print("%.4f %.8e %.8e %.8e\n", fn, fit->shear(fn), fit->rolling(fn), fit->twisting(fn));
  }
  envelopes.close();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return cli::run_program("formula_figures", [&] {
    std::string dir;
    cli::OptionParser p("formula_figures", "Writes the data of the formula figures (tools/formula_figures.gp).");
    p.positional("OUTPUT_DIR", dir, "directory for stiffness_vs_slenderness.dat and failure_envelopes.dat");
    return p.parse(argc, argv) ? write_figure_data(dir) : 0;
  });
}
