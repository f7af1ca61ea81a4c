// The reference integrator's boundaries and time integration as LAMMPS fixes, for the
// triaxial deck (in.cemented_triaxial):
//
// fix ID group bondlaw/walls xlo A xhi B ylo C yhi D zlo E zhi F [youngs Ep] [gain G] [integral N]
//   Six frictionless planar walls bounding the group (what examples/dem's
//   Simulation has): a normal spring Kn = 2 Ep r (Table 1's Kn,p of the
//   sphere's radius) per sphere touching a wall. Each axis is held, servoed
//   to a stress or moved at a speed (fix_modify below); the walls move at
//   the end of each step, never at a run's setup, so runs split in two
//   continue as one. Global vector (thermo f_ID[n], between runs too):
//   1-6 xlo xhi ylo yhi zlo zhi [m], 7-9 the mean stress on the two walls
//   normal to x, y, z (compression positive) [Pa], 10 the volume between
//   them [m^3], 11-13 the mean number of spheres touching each axis's two
//   walls. Global scalar: the wall springs' elastic energy [J]. Positions and
//   controls go into restart files (the fix re-issued with the same ID after
//   read_restart takes them back), the servo's learnt speeds too.
//   The servo (dem::servo's law): the walls move apart at v = p + u,
//   p = G e - gain p' (p' the last step's p: the error less what the move
//   not yet seen in the forces will take off), u += G e / integral each
//   step (integral action: the speed the sample's dilation needs), e =
//   stress - P, G = gain A / (Kn(mean radius) N dt) with N the spheres
//   touching the axis's walls; v clamped at a thousandth of the mean radius
//   per step (u not learnt then); p' and u 0 at a new control or target.
//   Default gain 1, integral 20 steps (integral 0: proportional only).
// fix_modify ID x|y|z stress P   servo both walls of the axis to the compressive stress P [Pa]
// fix_modify ID x|y|z speed V    both walls move towards each other at V [m/s] each (negative: apart)
// fix_modify ID x|y|z hold       both walls stay (the default)
//
// fix ID group bondlaw/leapfrog [damping alpha]
//   The reference integrator's time integration (in place of fix nve/sphere):
//   leapfrog with Cundall's local non-viscous damping, each force and torque
//   component F of the group's spheres taken as F - alpha |F| sign(v) with v
//   the half-step velocity (v and omega hold the half-step values, as in
//   examples/dem), then v += F dt / m, x += v dt; omega likewise with the
//   solid sphere's I = 0.4 m r^2. Forces of every style and fix (walls
//   included) are damped; nothing is kept between steps but v and omega, so
//   runs split in two and restarts continue as one run. Default alpha 0.7.
#pragma once

#include "fix.h"

#include <array>

namespace LAMMPS_NS {

class FixBondlawWalls : public Fix {
 public:
  FixBondlawWalls(LAMMPS *lmp, int narg, char **arg);
  int setmask() override;
  void init() override;
  void setup(int vflag) override { post_force(vflag); }
  void post_force(int vflag) override;
  void end_of_step() override;
  double compute_scalar() override { return energy_; }
  double compute_vector(int n) override;
  int modify_param(int narg, char **arg) override;
  void write_restart(FILE *fp) override;
  void restart(char *buf) override;

 private:
  enum class Control { hold = 0, stress = 1, speed = 2 };
  double area(int axis) const;
  void set_velocity(int axis);
  double stress(int axis) const { return 0.5 * (force_low_[axis] + force_high_[axis]) / area(axis); }
  std::array<double, 3> low_{}, high_{};                 // wall positions [m]
  std::array<Control, 3> control_{Control::hold, Control::hold, Control::hold};
  std::array<double, 3> target_{};                       // stress [Pa] or speed [m/s], by control
  std::array<double, 3> velocity_{};                     // > 0: the axis's walls move apart at this speed each
  std::array<double, 3> learnt_{}, proportional_{};      // the servo's u and p' [m/s], by axis
  double youngs_ = 0.7e9, gain_ = 1, integral_ = 20;     // dem::servo_alpha, dem::servo_integral_steps [steps]
  double mean_radius_ = 0;                               // of the group, at init
  // The last force evaluation's sums over every rank: the compressive force on each wall [N], the spheres
  // touching it, the springs' energy.
  std::array<double, 3> force_low_{}, force_high_{}, touching_low_{}, touching_high_{};
  double energy_ = 0;
};

class FixBondlawLeapfrog : public Fix {
 public:
  FixBondlawLeapfrog(LAMMPS *lmp, int narg, char **arg);
  int setmask() override;
  void init() override;
  void initial_integrate(int vflag) override;
  void final_integrate() override;

 private:
  double damping_ = 0.7;
};

}  // namespace LAMMPS_NS
