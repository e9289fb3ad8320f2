#pragma once
// The one rule for scales double precision resolves (docs/robustness.md "Scales"):
// a ratio of two of a problem's scales must lie in [kScaleLo, kScaleHi], and one
// outside is refused naming the ratio, by the geometry (geometry.cpp) and the
// compliance (insertion_driver.cpp) alike.
#include <fmt/format.h>

#include <string_view>

#include "dualpeg/errors.hpp"

namespace dualpeg {

inline constexpr double kScaleLo = 1e-12, kScaleHi = 1e12;

// owner: the field group ("geometry", "compliance"); lost: what round-off loses
// beyond the bound ("the diagram", "the balance").
[[noreturn]] inline void refuse_scale(std::string_view owner, std::string_view lost, std::string_view what,
                                      double value, std::string_view bound) {
  throw InputError(fmt::format(
      "{}: the scales are too far apart to compute with: {} = {:.3g} ({}; double precision "
      "cannot resolve {} beyond)",
      owner, what, value, bound, lost));
}

}  // namespace dualpeg
