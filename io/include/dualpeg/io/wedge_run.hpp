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

#include "dualpeg/io/parts_file.hpp"
#include "dualpeg/row.hpp"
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

// `dualpeg wedge --parts FILE --depth L`: per tilt sign, the state the row
// reaches at the depth (row.hpp: states_at_depth, with witnesses) and the
// exact wedging test of its contacts, any number of them. {"parts" (as
// states_run.hpp's), "depth", "tilts": [{"tilt", "theta", "offset", "name",
// "possible", "reason", "contacts": [{"site", "x", "z", "n", "mu"}] (exact
// points in P, normals), "witness"}]}.
nlohmann::json row_wedge_json(const PartsFile& parts, const RowDepthStates& at);

}  // namespace dualpeg::io
