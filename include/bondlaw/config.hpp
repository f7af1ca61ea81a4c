// bondlaw: 3D bonded contact model of Shen, Jiang & Thornton (2016).
// Build-wide macros shared by every header.
#pragma once

#define BONDLAW_VERSION_MAJOR 0
#define BONDLAW_VERSION_MINOR 1
#define BONDLAW_VERSION_PATCH 0

// Marks every function a host may call per contact per step, so that the same
// source compiles for CPU and CUDA device code.
#if defined(__CUDACC__)
#define BONDLAW_HOST_DEVICE __host__ __device__
#else
#define BONDLAW_HOST_DEVICE
#endif
