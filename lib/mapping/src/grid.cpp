#include <beyond/core/params.hpp>
#include <beyond/mapping/grid.hpp>

#include <string>

namespace beyond {

const ParamTable<GridGeometry>& grid_geometry_params() {
  static const ParamTable<GridGeometry> t =
      ParamTable<GridGeometry>()
          .integer("size", &GridGeometry::size, 1, 16384, "cells", "cells per side")
          .number("resolution", &GridGeometry::resolution, 0, 1e3, "m", "cell side",
                  /*lo_open=*/true);
  return t;
}

void GridGeometry::validate(const std::string& source) const {
  grid_geometry_params().validate(*this, source, "grid.");
}

}  // namespace beyond
