// The batched-path tests once more with pass 1 cloned the way a host built
// for the baseline target clones it (BONDLAW_KERNEL_TARGETS, batch_kernel.hpp;
// the LAMMPS bond style's default-target build): the clone the loader picks
// on this machine must agree with the scalar step bit for bit as well.
#define BONDLAW_KERNEL_TARGETS \
  __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "avx2", "default")))
#include "test_batch.cpp"
