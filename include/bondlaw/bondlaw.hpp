// bondlaw: the 3D bonded contact model of Shen, Jiang & Thornton,
// "DEM simulation of bonded granular material. Part I", Computers and
// Geotechnics 75 (2016) 192-209. Umbrella header.
//
// Where each part of the paper lives:
//   Table 1 (unbonded contact)         unbonded.hpp
//   Eqs. 1, 15, bond volume            geometry.hpp
//   Eqs. 2-8 (bond stiffness)          stiffness.hpp
//   Eqs. 9-12 (bond strength), fit     strength.hpp
//   Eq. 13 (failure criterion)         failure.hpp
//   Table 2 constants of one bond      bond.hpp
//   Eq. 16 (bond distribution)         distribution.hpp
//   Section 4.1 parameters             parameters.hpp
// Units are SI; normal forces are positive in compression.
#pragma once

#include "bond.hpp"
#include "config.hpp"
#include "distribution.hpp"
#include "failure.hpp"
#include "geometry.hpp"
#include "parameters.hpp"
#include "stiffness.hpp"
#include "strength.hpp"
#include "unbonded.hpp"
#include "vec3.hpp"
