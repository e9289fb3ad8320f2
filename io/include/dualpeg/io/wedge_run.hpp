// dualpeg io — `dualpeg wedge --contacts FILE`: can a contact set in the
// format of `derive` wedge at a geometry, and the JSON of the answer; shared
// with the Python module's dualpeg.wedging() so that both give the same object.
//
// The contact set's symbolic positions are evaluated at the geometry (μ at
// every contact); normals are the file's n = ±1 along x (small-angle
// contacts); ties (tied_to, ratio) belong to the sliding line and are not
// used: every contact's force is free in its friction cone (wedging.hpp).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "dualpeg/wedging.hpp"

namespace dualpeg::io {

// One wedging test of a contact set.
struct WedgeRun {
  std::string name;
  Geometry g;
  std::vector<FrictionContact> contacts;
  bool has_ties = false;
  WedgingResult result;
};

inline constexpr const char* kTiesNote =
    "ties (tied_to, ratio) are not used: each contact's force is free in its friction cone";

// Reads the contact set (verify/contact_set.hpp) and tests it at the geometry;
// InputError naming the file and contact for an expression without a value.
WedgeRun wedge_run(const std::string& contacts, const Geometry& geometry);

// {"possible", "witness", "reason", "name", "geometry", "contacts": [{"site",
//  "x", "z", "n", "mu"}], "ties_ignored"}.
nlohmann::json wedge_json(const WedgeRun& run);

}  // namespace dualpeg::io
