// bondlaw: the 3D bonded contact model of Shen, Jiang & Thornton,
// "DEM simulation of bonded granular material. Part I", Computers and
// Geotechnics 75 (2016) 192-209. Umbrella header.
//
// Where each part of the paper lives:
//   Table 1 (unbonded contact, its response)  unbonded.hpp
//   Eqs. 1, 15, bond volume                   geometry.hpp
//   Eqs. 2-8 (bond stiffness)                 stiffness.hpp
//   Eqs. 9-12 (bond strength), fit            strength.hpp
//   Eq. 13 (failure criterion)                failure.hpp
//   Table 2: one bond's constants, springs    bond.hpp
//   Eq. 16 (bond distribution)                distribution.hpp
//   Section 3: cementing a packing            cementation.hpp
//   Section 4.1 parameters                    parameters.hpp
//   Section 2.5 post-failure rules            post_failure.hpp
//   the contact state, events (one table)     state.hpp
//   the elastic energy of a contact           energy.hpp
//   objectivity: the frame turn               frame_turn.hpp
//   Fig. 3: one contact-step, written once    step.hpp
//   the law a host calls                      contact.hpp (feature switches in features.hpp)
//   kinematics of one contact                 kinematics.hpp
//   critical time step                        timestep.hpp
//   many contacts at once (SoA)               batch.hpp
//   the host's particle arrays, batched       host_arrays.hpp
//   checkpoints: layout tag, save and load    checkpoint.hpp
//   Eigen and raw-array adapters              eigen.hpp (not included here: include it where needed)
// Units are SI; normal forces are positive in compression.
#pragma once

#include "batch.hpp"
#include "bond.hpp"
#include "cementation.hpp"
#include "checkpoint.hpp"
#include "contact.hpp"
#include "config.hpp"
#include "distribution.hpp"
#include "energy.hpp"
#include "failure.hpp"
#include "features.hpp"
#include "frame_turn.hpp"
#include "geometry.hpp"
#include "host_arrays.hpp"
#include "kinematics.hpp"
#include "parameters.hpp"
#include "post_failure.hpp"
#include "state.hpp"
#include "step.hpp"
#include "stiffness.hpp"
#include "strength.hpp"
#include "timestep.hpp"
#include "unbonded.hpp"
#include "vec3.hpp"
