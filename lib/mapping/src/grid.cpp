#include <beyond/core/error.hpp>
#include <beyond/mapping/grid.hpp>

#include <cmath>
#include <string>

namespace beyond {

void GridGeometry::validate(const std::string& source) const {
  if (size < 1 || size > 16384)
    throw InputError(source, "size", "must be in [1, 16384], got " + std::to_string(size));
  if (!(resolution > 0.0) || !std::isfinite(resolution))
    throw InputError(source, "resolution", "must be a finite number > 0");
}

}  // namespace beyond
