#pragma once
// Hand-built sensor frames for the agent tests.
#include <beyond/render/sensors.hpp>

namespace beyond::test {

/// A frame of `s`'s size with every pixel far (max_depth) and no semantics (object id 0,
/// category -1): open floor all around, nothing seen.
inline Frame far_frame(const SensorSpec& s) {
  Frame f;
  f.width = s.width;
  f.height = s.height;
  f.depth.assign(f.num_pixels(), static_cast<float>(s.max_depth));
  f.object_id.assign(f.num_pixels(), 0);
  f.category.assign(f.num_pixels(), -1);
  return f;
}

}  // namespace beyond::test
