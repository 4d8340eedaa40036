// Connected components of a mask, for the nodata regions (sea or void) and the classifier's sea.
#pragma once
#include <cstdint>

#include "core/image.h"

namespace panomap {

struct Components {
  Image<int32_t> label;  // component of each cell where the mask is set, -1 elsewhere
  int count = 0;
};

// 8-connected components of the cells where `mask` is non-zero, numbered in scan order.
Components connected_components(const Image<uint8_t>& mask);

}  // namespace panomap
