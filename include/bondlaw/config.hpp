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

// Small hot helpers are forced inline: a 3-vector returned through memory
// and reloaded as a vector register stalls store forwarding, which cost the
// scalar step several times its arithmetic before this was added.
#if defined(__CUDACC__)
#define BONDLAW_INLINE __forceinline__
#define BONDLAW_COLD __noinline__
#define BONDLAW_NOINLINE __noinline__
#elif defined(__GNUC__) || defined(__clang__)
#define BONDLAW_INLINE inline __attribute__((always_inline))
#define BONDLAW_COLD __attribute__((noinline, cold))
#define BONDLAW_NOINLINE __attribute__((noinline))
#else
#define BONDLAW_INLINE inline
#define BONDLAW_COLD
#define BONDLAW_NOINLINE
#endif

// The same for a lambda, written after its parameter list: a helper lambda of
// the step that GCC leaves out of line (it is called from two branches)
// returns its vectors through memory and costs the scalar step 2-3x.
#if (defined(__GNUC__) || defined(__clang__)) && !defined(__CUDACC__)
#define BONDLAW_LAMBDA_INLINE __attribute__((always_inline))
#else
#define BONDLAW_LAMBDA_INLINE
#endif
