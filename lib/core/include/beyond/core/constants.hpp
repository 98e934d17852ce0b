#pragma once
/// @file Mathematical constants shared by the modules.

namespace beyond {

/// π to double precision (std::numbers::pi is C++20; this project builds as C++17).
inline constexpr double kPi = 3.14159265358979323846;

}  // namespace beyond
