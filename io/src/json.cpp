#include "dualpeg/io/json.hpp"

#include <cmath>

namespace dualpeg::io {

nlohmann::json number(double v) {
  if (std::isfinite(v)) return v;
  if (std::isnan(v)) return "nan";
  return v > 0 ? "inf" : "-inf";
}

nlohmann::json geometry_json(const Geometry& g) {
  return {{"mu", g.friction.mu}, {"l", g.l},   {"r1", g.r1},        {"r2", g.r2},
          {"sp", g.sp}, {"sh", g.sh}, {"r", g.r()}, {"lambda", g.lambda()}};
}

nlohmann::json ratios_json(const ForceRatios& kq) { return {{"k", number(kq.k)}, {"q", number(kq.q)}}; }

nlohmann::json line_json(const SlidingLine& line, Tilt tilt) {
  nlohmann::json j = {{"tilt", std::string(1, tilt_sign(tilt))}};
  if (line.vertical) {
    j["vertical"] = true;
    j["x"] = line.x;
    j["jam_side"] = line.jam_side > 0 ? "right" : "left";
  } else {
    j["slope"] = line.slope;
    j["intercept"] = line.intercept;
    j["x_min"] = number(line.x_min);
    j["x_max"] = number(line.x_max);
    j["jam_side"] = line.jam_side > 0 ? "above" : "below";
  }
  return j;
}

nlohmann::json printed_line_json(const paper::PrintedLine& line, Tilt tilt) {
  nlohmann::json j = {{"tilt", std::string(1, tilt_sign(tilt))}};
  if (line.vertical) {
    j["vertical"] = true;
    j["x"] = line.x;
  } else {
    j["slope"] = line.slope;
    j["intercept"] = line.intercept;
  }
  return j;
}

nlohmann::json region_json(const Region& region) {
  nlohmann::json vertices = nlohmann::json::array();
  for (const auto& v : region.vertices) vertices.push_back({v.x(), v.y()});
  return {{"bounded", region.bounded},
          {"empty", region.empty()},
          {"vertices", vertices},
          {"area", region.bounded ? nlohmann::json(region.area) : nlohmann::json(nullptr)}};
}

}  // namespace dualpeg::io
