// The batched pass for the feature sets hosts step most, compiled by
// vectorized.cmake with GCC's vectorizer report: pass 1's loop must be
// reported vectorized for each (a conditional in the step can silently turn
// it scalar: once Modification 2's slip measure did, 5x slower).
#include <bondlaw/batch.hpp>

#define BONDLAW_INSTANTIATE(T, F)                                                                        \
  template std::size_t bondlaw::step_batch<T, bondlaw::F, bondlaw::LinearContactShrink<T>>(             \
      const bondlaw::ContactLaw<T, bondlaw::F, bondlaw::LinearContactShrink<T>>&,                        \
      const bondlaw::ContactView<T, bondlaw::F>&, const bondlaw::KinematicsView<T>&,                     \
      const bondlaw::LoadsView<T>&, std::uint8_t*, bondlaw::NoBreakageHandler&&) noexcept;
BONDLAW_INSTANTIATE(double, full_model)
BONDLAW_INSTANTIATE(double, full_model_with_energy)
