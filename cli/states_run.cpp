#include "states_run.hpp"

#include <algorithm>

#include "support/json.hpp"

namespace dualpeg::cli {

StatesResult states_at(const Geometry& g, const Holes& h, double depth, std::optional<double> tilt) {
  StatesResult res;
  res.g = g;
  res.g.l = depth;
  res.h = h;
  res.depths.push_back(states_at_depth(res.g, res.h, depth));
  for (Tilt t : {Tilt::Plus, Tilt::Minus})
    res.onsets[t == Tilt::Plus ? 0 : 1] = wedging_onsets(res.g, res.h, t);
  if (tilt) {
    res.tilt = *tilt;
    res.fit = fit(res.g, res.h, depth, *tilt);
    if (*tilt != 0) res.forming = forming_state(res.g, res.h, *tilt);
  }
  return res;
}

StatesResult states_over(const Geometry& g, const Holes& h, double lo, double hi, int samples) {
  StatesResult res;
  res.g = g;
  res.g.l = lo;
  res.h = h;
  res.range = true;
  res.range_lo = lo;
  res.range_hi = hi;
  res.depths = sweep_depths(res.g, res.h, lo, hi, samples);
  return res;
}

nlohmann::json wedging_json(const StateWedging& w) {
  nlohmann::json j;
  j["possible"] = w.result.possible;
  if (!w.result.reason.empty()) j["reason"] = w.result.reason;
  nlohmann::json contacts = nlohmann::json::array();
  for (const auto& c : w.contacts)
    contacts.push_back({{"name", c.name}, {"p", {c.p.x(), c.p.y()}}, {"n", {c.n.x(), c.n.y()}},
                        {"mu", c.mu}});
  j["contacts"] = std::move(contacts);
  if (!w.result.witness.empty()) {
    nlohmann::json witness = nlohmann::json::array();
    for (const auto& f : w.result.witness)
      witness.push_back({{"name", f.name}, {"normal", f.normal}, {"tangential", f.tangential}});
    j["witness"] = std::move(witness);
  }
  return j;
}

namespace {

nlohmann::json sites_json(SiteSet set) {
  std::vector<std::string> names;
  for (Site s : kAllSites)
    if (set.contains(s)) names.emplace_back(site_name(s));
  std::sort(names.begin(), names.end());
  return names;
}

nlohmann::json tilt_json(const TiltResult& r) {
  nlohmann::json j;
  j["tilt"] = std::string(1, tilt_sign(r.largest.tilt));
  j["theta_max"] = r.largest.theta;
  j["offset"] = r.largest.x0;
  j["active"] = sites_json(r.largest.active);
  j["mode"] = r.state.mode ? nlohmann::json(std::string(mode_name(*r.state.mode))) : nlohmann::json();
  j["name"] = r.state.name;
  j["limit"] = tilt_limit_name(r.largest.limit);
  j["line"] = r.line ? line_json(*r.line, r.largest.tilt) : nlohmann::json();
  j["wedging"] = wedging_json(r.wedging);
  return j;
}

nlohmann::json depth_json(const DepthResult& d) {
  nlohmann::json tilts = nlohmann::json::array();
  for (const auto& t : d.tilts) tilts.push_back(tilt_json(t));
  return tilts;
}

}  // namespace

nlohmann::json states_json(const StatesResult& r) {
  nlohmann::json geometry = geometry_json(r.g);
  geometry.erase("l");  // the depth is reported on its own
  geometry.erase("lambda");
  geometry["R1"] = r.h.R1;
  geometry["R2"] = r.h.R2;
  geometry["c1"] = clearance_left(r.g, r.h);
  geometry["c2"] = clearance_right(r.g, r.h);
  nlohmann::json j;
  j["geometry"] = geometry;
  if (!r.range) {
    j["depth"] = r.depths[0].depth;
    j["tilts"] = depth_json(r.depths[0]);
    if (r.fit) {
      const FitInterval& f = *r.fit;
      j["fit"] = {{"tilt", r.tilt},
                  {"empty", f.empty},
                  {"in_hole", f.in_hole},
                  {"lo", f.lo},
                  {"hi", f.hi},
                  {"at_lo", f.empty ? nlohmann::json::array() : sites_json(f.at_lo)},
                  {"at_hi", f.empty ? nlohmann::json::array() : sites_json(f.at_hi)},
                  {"reason", f.reason}};
    }
    if (r.forming) {
      const FormingState& f = *r.forming;
      j["forming"] = {{"tilt", r.tilt},
                      {"exists", f.depth.exists},
                      {"depth", f.depth.exists ? nlohmann::json(f.depth.l) : nlohmann::json()},
                      {"offset", f.depth.exists ? nlohmann::json(f.depth.x0) : nlohmann::json()},
                      {"active", sites_json(f.depth.active)},
                      {"mode", f.state.mode ? nlohmann::json(std::string(mode_name(*f.state.mode)))
                                            : nlohmann::json()},
                      {"name", f.depth.exists ? f.state.name : f.depth.reason},
                      {"wedging", wedging_json(f.wedging)}};
    }
    nlohmann::json onsets = nlohmann::json::array();
    for (const auto& per_tilt : r.onsets)
      for (const auto& on : per_tilt)
        onsets.push_back({{"tilt", std::string(1, on.theta_small_angle >= 0 ? '+' : '-')},
                          {"name", on.name},
                          {"sites", sites_json(on.pair)},
                          {"room", on.room},
                          {"spread", on.spread},
                          {"theta_small_angle", on.theta_small_angle},
                          {"theta_exact", on.found ? nlohmann::json(on.theta_exact) : nlohmann::json()},
                          {"depth_at_onset", on.found ? nlohmann::json(on.depth_at_onset) : nlohmann::json()},
                          {"forms_first", on.forms_first}});
    j["wedging_onsets"] = std::move(onsets);
  } else {
    j["depth_range"] = {r.range_lo, r.range_hi};
    nlohmann::json samples = nlohmann::json::array();
    for (const auto& d : r.depths) samples.push_back({{"depth", d.depth}, {"tilts", depth_json(d)}});
    j["samples"] = std::move(samples);
  }
  return j;
}

}  // namespace dualpeg::cli
