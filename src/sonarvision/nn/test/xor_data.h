#pragma once
// The XOR problem as a data set, `copies` times over: a small test that needs a hidden layer.

#include "sonarvision/core/dataset.h"

namespace sv::test {

inline Dataset Xor(int copies) {
  Dataset d;
  d.relation = "xor";
  d.attributes = {{"a", false, {}}, {"b", false, {}}, {"class", true, {"zero", "one"}}};
  d.class_index = 2;
  for (int c = 0; c < copies; ++c) {
    for (int a = 0; a < 2; ++a) {
      for (int b = 0; b < 2; ++b) d.Add({double(a), double(b), double(a ^ b)});
    }
  }
  return d;
}

}  // namespace sv::test
