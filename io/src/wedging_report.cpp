#include "dualpeg/io/wedging_report.hpp"

#include <fmt/format.h>

#include "dualpeg/io/json.hpp"

namespace dualpeg::io {

nlohmann::json wedging_json(const WedgingResult& r) {
  nlohmann::json witness = nlohmann::json::array();
  for (const auto& f : r.witness)
    witness.push_back({{"site", f.name}, {"normal", number(f.normal)},
                       {"tangential", number(f.tangential)}});
  return {{"possible", r.possible}, {"witness", witness}, {"reason", r.reason}};
}

ModeWedging mode_wedging(Mode m, const Geometry& g) {
  return {wedging_test(mode_friction_contacts(m, Tilt::Plus, g)),
          wedging_test(mode_friction_contacts(m, Tilt::Minus, g))};
}

std::string ModeWedging::reason() const {
  if (!possible()) return fmt::format("either tilt: {}", plus.reason);
  const bool minus_only = minus.possible && !plus.possible;
  return fmt::format("tilt {}: {}", minus_only ? '-' : '+', minus_only ? minus.reason : plus.reason);
}

nlohmann::json wedging_json(const ModeWedging& w) {
  nlohmann::json tilts = nlohmann::json::array();
  for (auto [t, r] : {std::pair{Tilt::Plus, &w.plus}, std::pair{Tilt::Minus, &w.minus}}) {
    nlohmann::json j = wedging_json(*r);
    j["tilt"] = std::string(1, tilt_sign(t));
    tilts.push_back(j);
  }
  return {{"possible", w.possible()},
          {"contacts", "small-angle"},
          {"reason", w.reason()},
          {"tilts", tilts}};
}

std::string wedging_words(const ModeWedging& w, bool slide) {
  if (!w.possible()) return "no wedging at this depth";
  return slide ? "wedging possible at this depth: a slide verdict does not guarantee motion"
               : "wedging possible at this depth";
}

}  // namespace dualpeg::io
