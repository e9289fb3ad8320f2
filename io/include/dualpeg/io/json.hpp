// dualpeg io — the JSON shapes every subcommand shares, so that a geometry, a
// line or a region looks the same in every output.
//
// Non-finite numbers, which JSON cannot hold, are written as the strings "inf",
// "-inf" (and "nan", which the model never produces for valid input).
#pragma once

#include <nlohmann/json.hpp>

#include "dualpeg/diagram.hpp"
#include "dualpeg/paper.hpp"

namespace dualpeg::io {

nlohmann::json number(double v);
nlohmann::json geometry_json(const Geometry& g);
nlohmann::json ratios_json(const ForceRatios& kq);
// {"tilt", "slope", "intercept", "x_min", "x_max", "jam_side"} or
// {"tilt", "vertical": true, "x", "jam_side"}.
nlohmann::json line_json(const SlidingLine& line, Tilt tilt);
nlohmann::json printed_line_json(const paper::PrintedLine& line, Tilt tilt);
// {"bounded", "empty", "vertices": [[X, Y], …], "area"} (area null when unbounded).
nlohmann::json region_json(const Region& region);

}  // namespace dualpeg::io
