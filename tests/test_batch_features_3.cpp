// The batched path equals the scalar step bit for bit for feature sets
// [78, 104) of every set the library admits (batch_equality.hpp; split in
// four programs to keep each compile short).
#include <doctest/doctest.h>

#include "batch_equality.hpp"

TEST_CASE("batched path equals the scalar step: feature sets 78 to 103") {
  static_assert(batch_test::feature_sets.second == 104, "the list of feature sets changed: split it anew");
  batch_test::compare_feature_sets<78, 104>();
}
