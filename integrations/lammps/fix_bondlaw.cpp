// fix bondlaw/walls and fix bondlaw/leapfrog (fix_bondlaw.h): the reference
// integrator's walls, servo and time integration in LAMMPS.
#include <mpi.h>

#include "lammps_fmt_compat.h"  // first: before any LAMMPS header

#include "fix_bondlaw.h"

#include <bondlaw/unbonded.hpp>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "lammps_input.h"
#include "modify.h"
#include "update.h"

using namespace LAMMPS_NS;
using namespace FixConst;
using namespace bondlaw_lammps;

namespace {

constexpr const char *walls_name = "fix bondlaw/walls";
constexpr const char *axis_names = "xyz";

// What goes into restart files: their count (the layout's mark: a file of another layout is refused,
// never read past its end), 6 positions, 3 velocities, 3 controls, 3 targets, the servo's 3 u and 3 p'.
constexpr int restart_values = 22;

}  // namespace

// ---- fix bondlaw/walls ----

FixBondlawWalls::FixBondlawWalls(LAMMPS *lmp, int narg, char **arg) : Fix(lmp, narg, arg) {
  bool given[6] = {};
  static const char *names[6] = {"xlo", "xhi", "ylo", "yhi", "zlo", "zhi"};
  for (int i = 3; i < narg; i += 2) {
    const std::string key = arg[i];
    if (i + 1 >= narg) fail_all(error, std::string(walls_name) + ": " + key + " needs a value");
    const auto named = std::find_if(std::begin(names), std::end(names), [&](const char *n) { return key == n; });
    if (named != std::end(names)) {
      const auto k = std::size_t(named - std::begin(names));
      (k % 2 == 0 ? low_ : high_)[k / 2] = number(error, walls_name, key, arg[i + 1]);
      given[k] = true;
    } else if (key == "youngs") {
      youngs_ = number(error, walls_name, key, arg[i + 1]);
      if (!(youngs_ > 0))
        fail_all(error, std::string(walls_name) + ": youngs = " + arg[i + 1] + " is invalid; valid range: (0, inf) Pa");
    } else if (key == "gain") {
      gain_ = number(error, walls_name, key, arg[i + 1]);
      if (!(gain_ > 0 && gain_ <= 1))
        fail_all(error, std::string(walls_name) + ": gain = " + arg[i + 1] + " is invalid; valid range: (0, 1]");
    } else if (key == "integral") {
      integral_ = number(error, walls_name, key, arg[i + 1]);
      if (!(integral_ == 0 || (integral_ >= 1 && integral_ < 1e300)))
        fail_all(error, std::string(walls_name) + ": integral = " + arg[i + 1] +
                            " is invalid; valid range: 0 (proportional only) or [1, inf) steps");
    } else {
      fail_all(error, std::string(walls_name) + ": unknown keyword '" + key +
                          "'; expected xlo xhi ylo yhi zlo zhi (all six), youngs, gain, integral");
    }
  }
  for (int k = 0; k < 6; ++k)
    if (!given[k])
      fail_all(error, std::string(walls_name) + ": the wall position " + names[k] + " is missing (give all six)");
  for (int a = 0; a < 3; ++a)
    if (!(low_[std::size_t(a)] < high_[std::size_t(a)]))
      fail_all(error, std::string(walls_name) + ": " + names[2 * a] + " = " + shortest(low_[std::size_t(a)]) +
                          " must be below " + names[2 * a + 1] + " = " + shortest(high_[std::size_t(a)]));
  scalar_flag = 1;
  extscalar = 1;
  energy_global_flag = 1;
  vector_flag = 1;
  size_vector = 13;
  extvector = 0;
  global_freq = 1;
  restart_global = 1;
}

int FixBondlawWalls::setmask() { return POST_FORCE | END_OF_STEP; }

void FixBondlawWalls::init() {
  if (!atom->radius_flag) fail_all(error, std::string(walls_name) + " needs atom radii (atom_style sphere)");
  double sums[2] = {0, 0}, mine[2] = {0, 0};
  for (int i = 0; i < atom->nlocal; ++i)
    if (atom->mask[i] & groupbit) mine[0] += atom->radius[i], mine[1] += 1;
  MPI_Allreduce(mine, sums, 2, MPI_DOUBLE, MPI_SUM, world);
  if (sums[1] == 0) fail_all(error, std::string(walls_name) + ": its group has no atoms");
  mean_radius_ = sums[0] / sums[1];
}

double FixBondlawWalls::area(int axis) const {
  const auto size = [&](int a) { return high_[std::size_t(a)] - low_[std::size_t(a)]; };
  return axis == 0 ? size(1) * size(2) : axis == 1 ? size(0) * size(2) : size(0) * size(1);
}

// Each sphere's wall springs, summed per wall over every rank (the servo and the outputs use the sums).
void FixBondlawWalls::post_force(int) {
  double local[13] = {};  // force low x3, force high x3, touching low x3, touching high x3, energy
  double **x = atom->x, **f = atom->f, *radius = atom->radius;
  const int *mask = atom->mask;
  for (int i = 0; i < atom->nlocal; ++i) {
    if (!(mask[i] & groupbit)) continue;
    const double k = bondlaw::particle_normal_stiffness(youngs_, radius[i]);
    for (int a = 0; a < 3; ++a) {
      const double under = radius[i] - (x[i][a] - low_[std::size_t(a)]);
      const double over = radius[i] - (high_[std::size_t(a)] - x[i][a]);
      if (under > 0) {
        f[i][a] += k * under;
        local[a] += k * under;
        local[6 + a] += 1;
        local[12] += 0.5 * k * under * under;
      }
      if (over > 0) {
        f[i][a] -= k * over;
        local[3 + a] += k * over;
        local[9 + a] += 1;
        local[12] += 0.5 * k * over * over;
      }
    }
  }
  double sums[13];
  MPI_Allreduce(local, sums, 13, MPI_DOUBLE, MPI_SUM, world);
  for (std::size_t a = 0; a < 3; ++a) {
    force_low_[a] = sums[a];
    force_high_[a] = sums[3 + a];
    touching_low_[a] = sums[6 + a];
    touching_high_[a] = sums[9 + a];
  }
  energy_ = sums[12];
}

// The walls move by the velocity set from the previous step's forces (as
// examples/dem: servo, then the step, then the walls move), then the next
// velocity comes from this step's.
void FixBondlawWalls::end_of_step() {
  const double dt = update->dt;
  for (std::size_t a = 0; a < 3; ++a) {
    low_[a] -= velocity_[a] * dt;
    high_[a] += velocity_[a] * dt;
  }
  for (int a = 0; a < 3; ++a) set_velocity(a);
}

// velocity_[a] > 0: the axis's walls move apart at that speed each (dem::servo's law for a stress, which
// takes the last forces into the servo's state: once a step, as dem::servo).
void FixBondlawWalls::set_velocity(int a) {
  const double dt = update->dt;
  const auto s = std::size_t(a);
  switch (control_[s]) {
    case Control::hold: velocity_[s] = 0; break;
    case Control::speed: velocity_[s] = -target_[s]; break;
    case Control::stress: {
      const double touching = std::max(1.0, 0.5 * (touching_low_[s] + touching_high_[s]));
      const double stiffness = bondlaw::particle_normal_stiffness(youngs_, mean_radius_);
      const double gain = gain_ * area(a) / (stiffness * touching * dt);
      const double limit = 1e-3 * mean_radius_ / dt;  // never faster than a thousandth of a radius per step
      const double error = stress(a) - target_[s];
      const double proportional = gain * error - gain_ * proportional_[s];  // less the move not yet seen
      if (integral_ > 0) {
        const double learnt = learnt_[s] + gain * error / integral_;
        if (std::abs(proportional + learnt) <= limit) learnt_[s] = learnt;  // no wind-up on a clamped step
      }
      velocity_[s] = std::clamp(proportional + learnt_[s], -limit, limit);
      proportional_[s] = velocity_[s] - learnt_[s];
      break;
    }
  }
}

double FixBondlawWalls::compute_vector(int n) {
  if (n < 6) return n % 2 == 0 ? low_[std::size_t(n / 2)] : high_[std::size_t(n / 2)];
  if (n < 9) return stress(n - 6);
  if (n == 9) return (high_[0] - low_[0]) * (high_[1] - low_[1]) * (high_[2] - low_[2]);
  const auto a = std::size_t(n - 10);
  return 0.5 * (touching_low_[a] + touching_high_[a]);
}

// fix_modify ID x|y|z stress P | speed V | hold
int FixBondlawWalls::modify_param(int narg, char **arg) {
  const std::string axis = arg[0];
  if (axis.size() != 1 || !std::strchr(axis_names, axis[0])) return 0;
  const auto a = std::size_t(std::strchr(axis_names, axis[0]) - axis_names);
  const std::string where = "fix_modify " + std::string(id) + " " + axis;
  if (narg < 2) fail_all(error, where + ": expected 'stress P', 'speed V' or 'hold'");
  const std::string control = arg[1];
  const Control before = control_[a];
  const double target_before = target_[a];
  if (control == "hold") {
    control_[a] = Control::hold;
    target_[a] = 0;
  } else if (control == "stress" || control == "speed") {
    if (narg < 3) fail_all(error, where + " " + control + ": needs a value");
    const double v = number(error, where, control, arg[2]);
    if (control == "stress" && !(v >= 0))
      fail_all(error, where + ": stress = " + arg[2] + " is invalid; valid range: [0, inf) Pa (compression positive)");
    control_[a] = control == "stress" ? Control::stress : Control::speed;
    target_[a] = v;
  } else {
    fail_all(error, where + ": unknown control '" + control + "'; expected stress P, speed V or hold");
  }
  // A new control: the servo starts afresh and the axis's next speed comes from the last forces (dem::servo
  // before a step; needs a force evaluation). The other axes keep the speeds their last step set.
  if (control_[a] != before || target_[a] != target_before) {
    learnt_[a] = proportional_[a] = 0;
    if (update->dt > 0 && mean_radius_ > 0) set_velocity(int(a));
  }
  return control == "hold" ? 2 : 3;
}

void FixBondlawWalls::write_restart(FILE *fp) {
  if (comm->me != 0) return;
  double all[restart_values];
  all[0] = restart_values;
  double *values = all + 1;
  for (std::size_t a = 0; a < 3; ++a) {
    values[2 * a] = low_[a];
    values[2 * a + 1] = high_[a];
    values[6 + a] = velocity_[a];
    values[9 + a] = double(static_cast<int>(control_[a]));
    values[12 + a] = target_[a];
    values[15 + a] = learnt_[a];
    values[18 + a] = proportional_[a];
  }
  const int size = int(sizeof all);
  if (std::fwrite(&size, sizeof size, 1, fp) != 1 || std::fwrite(all, sizeof all, 1, fp) != 1)
    fail_one(error, std::string(walls_name) + ": writing the restart file failed: " + std::strerror(errno));
}

// The values as write_restart wrote them, each checked as the deck's (a restart or state file may be
// of another layout, or edited). Collective: every rank reads the same values.
void FixBondlawWalls::restart(char *buf) {
  double count = 0;
  std::memcpy(&count, buf, sizeof count);  // the first value first: an older file holds fewer
  if (count != double(restart_values))
    fail_all(error, std::string(walls_name) + ": the restart values are of another layout (" +
                        (std::isfinite(count) && count > 0 && count < 1e6 ? shortest(count) + " values" : "no count") +
                        ", this build keeps " + std::to_string(restart_values) + ")");
  double all[restart_values];
  std::memcpy(all, buf, sizeof all);
  const double *values = all + 1;
  const auto refuse = [&](const std::string &what, double v, const char *range) {
    fail_all(error, std::string(walls_name) + ": restart value " + what + " = " + shortest(v) +
                        " is out of range; valid range: " + range);
  };
  for (std::size_t a = 0; a < 3; ++a) {
    const std::string axis(1, axis_names[a]);
    for (const auto &[what, v] : {std::pair{axis + "lo", values[2 * a]}, std::pair{axis + "hi", values[2 * a + 1]},
                                  std::pair{axis + " speed", values[6 + a]}, std::pair{axis + " target", values[12 + a]},
                                  std::pair{axis + " servo u", values[15 + a]},
                                  std::pair{axis + " servo p'", values[18 + a]}})
      if (!std::isfinite(v)) refuse(what, v, "finite");
    if (!(values[2 * a] < values[2 * a + 1]))
      refuse(axis + "hi", values[2 * a + 1], ("above " + axis + "lo = " + shortest(values[2 * a])).c_str());
    const double control = values[9 + a];
    if (!(control == 0 || control == 1 || control == 2)) refuse(axis + " control", control, "0 (hold), 1 (stress), 2 (speed)");
    if (control == 1 && values[12 + a] < 0) refuse(axis + " target", values[12 + a], "[0, inf) Pa");
  }
  for (std::size_t a = 0; a < 3; ++a) {
    low_[a] = values[2 * a];
    high_[a] = values[2 * a + 1];
    velocity_[a] = values[6 + a];
    control_[a] = static_cast<Control>(int(values[9 + a]));
    target_[a] = values[12 + a];
    learnt_[a] = values[15 + a];
    proportional_[a] = values[18 + a];
  }
}

// ---- fix bondlaw/leapfrog ----

FixBondlawLeapfrog::FixBondlawLeapfrog(LAMMPS *lmp, int narg, char **arg) : Fix(lmp, narg, arg) {
  for (int i = 3; i < narg; i += 2) {
    const std::string key = arg[i];
    if (key != "damping")
      fail_all(error, "fix bondlaw/leapfrog: unknown keyword '" + key + "'; expected damping");
    if (i + 1 >= narg) fail_all(error, "fix bondlaw/leapfrog: damping needs a value");
    damping_ = number(error, "fix bondlaw/leapfrog", "damping", arg[i + 1]);
    if (!(damping_ >= 0 && damping_ < 1))
      fail_all(error,
               std::string("fix bondlaw/leapfrog: damping = ") + arg[i + 1] + " is invalid; valid range: [0, 1)");
  }
  time_integrate = 1;
}

int FixBondlawLeapfrog::setmask() { return INITIAL_INTEGRATE | FINAL_INTEGRATE; }

void FixBondlawLeapfrog::init() {
  if (!atom->sphere_flag)
    fail_all(error, "fix bondlaw/leapfrog needs atom_style sphere (radius, rmass, omega, torque)");
  for (int i = 0; i < atom->nlocal; ++i)
    if ((atom->mask[i] & groupbit) && !(atom->radius[i] > 0 && atom->rmass[i] > 0))
      fail_one(error, "fix bondlaw/leapfrog: atom " + std::to_string(atom->tag[i]) +
                          " has no positive radius and mass (point particles cannot be integrated)");
}

// x += v dt with the half-step velocity of the last step.
void FixBondlawLeapfrog::initial_integrate(int) {
  const double dt = update->dt;
  double **x = atom->x, **v = atom->v;
  const int *mask = atom->mask;
  for (int i = 0; i < atom->nlocal; ++i)
    if (mask[i] & groupbit)
      for (int a = 0; a < 3; ++a) x[i][a] += v[i][a] * dt;
}

// v += (F - alpha |F| sign(v)) dt / m, each component; omega likewise with the torque.
void FixBondlawLeapfrog::final_integrate() {
  const double dt = update->dt, alpha = damping_;
  double **v = atom->v, **f = atom->f, **omega = atom->omega, **torque = atom->torque;
  const double *radius = atom->radius, *rmass = atom->rmass;
  const int *mask = atom->mask;
  const auto advance = [alpha, dt](double &velocity, double load, double inertia) {
    const double sign = velocity > 0 ? 1.0 : velocity < 0 ? -1.0 : 0.0;
    velocity += (load - alpha * std::abs(load) * sign) / inertia * dt;
  };
  for (int i = 0; i < atom->nlocal; ++i) {
    if (!(mask[i] & groupbit)) continue;
    const double inertia = 0.4 * rmass[i] * radius[i] * radius[i];  // solid sphere, as examples/dem
    for (int a = 0; a < 3; ++a) {
      advance(v[i][a], f[i][a], rmass[i]);
      advance(omega[i][a], torque[i][a], inertia);
    }
  }
}
