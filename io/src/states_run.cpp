#include "dualpeg/io/states_run.hpp"

#include <algorithm>
#include <numbers>
#include <fmt/format.h>

#include "dualpeg/errors.hpp"
#include "dualpeg/parse.hpp"

#include "dualpeg/io/json.hpp"

namespace dualpeg::io {

StatesResult states_at(const Geometry& g, const Holes& h, double depth, std::optional<double> tilt) {
  StatesResult res;
  res.g = Geometry{g, g.friction, depth};
  res.h = h;
  res.at = states_at_depth(g, h, g.friction, depth);
  for (Tilt t : {Tilt::Plus, Tilt::Minus})
    res.onsets[t == Tilt::Plus ? 0 : 1] = wedging_onsets(g, h, g.friction, t);
  if (tilt) {
    res.tilt = *tilt;
    res.fit = fit(g, h, depth, *tilt);
    if (*tilt != 0) res.forming = forming_state(g, h, g.friction, *tilt);
  }
  return res;
}

void require_sweep_samples(long samples, std::string_view what) {
  // The one message of a count out of range (parse.hpp), as the command's --samples gives it.
  if (samples < kMinSweepSamples || samples > kMaxSweepSamples)
    throw whole_range_error(what, kMinSweepSamples, kMaxSweepSamples, std::to_string(samples));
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

// The keys of a tilt's state that two pegs and a row share.
nlohmann::json tilt_keys(Tilt tilt, double theta, double x0, nlohmann::json active, std::optional<Mode> mode,
                         const std::string& name, TiltLimit limit, const StateWedging& w) {
  nlohmann::json j;
  j["tilt"] = std::string(1, tilt_sign(tilt));
  j["theta_max"] = theta;
  j["offset"] = x0;
  j["active"] = std::move(active);
  j["mode"] = mode ? nlohmann::json(std::string(mode_name(*mode))) : nlohmann::json();
  j["name"] = name;
  j["limit"] = tilt_limit_name(limit);
  j["wedging"] = wedging_json(w);
  return j;
}

nlohmann::json tilt_json(const TiltResult& r) {
  const LargestTilt& lt = r.largest;
  nlohmann::json j = tilt_keys(lt.tilt, lt.theta, lt.x0, sites_json(lt.active), r.state.mode, r.state.name,
                               lt.limit, r.wedging);
  j["line"] = r.line ? line_json(*r.line, lt.tilt) : nlohmann::json();
  return j;
}

nlohmann::json depth_json(const DepthResult& d) {
  nlohmann::json tilts = nlohmann::json::array();
  for (const auto& t : d.tilts) tilts.push_back(tilt_json(t));
  return tilts;
}

// The parts as every states JSON gives them.
nlohmann::json parts_json(const Geometry& g, const Holes& h) {
  nlohmann::json geometry = geometry_json(g);
  geometry.erase("l");  // the depth is reported on its own
  geometry.erase("lambda");
  geometry["R1"] = h.R1;
  geometry["R2"] = h.R2;
  geometry["c1"] = clearance_left(g, h);
  geometry["c2"] = clearance_right(g, h);
  return geometry;
}

// `text` (a dump(2)) as it stands `levels` deep in an enclosing dump(2).
std::string indented(std::string text, int levels) {
  const std::string pad(static_cast<std::size_t>(2 * levels), ' ');
  for (std::size_t at = text.find('\n'); at != std::string::npos; at = text.find('\n', at + 1))
    text.insert(at + 1, pad);
  return text;
}

}  // namespace

nlohmann::json states_json(const StatesResult& r) {
  nlohmann::json j;
  j["geometry"] = parts_json(r.g, r.h);
  j["depth"] = r.at.depth;
  j["tilts"] = depth_json(r.at);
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
  return j;
}

// The keys of the sweep's object sort as "depth_range" < "geometry" <
// "samples" (nlohmann::json's order), so the samples come last and can be
// appended to the head's text.
std::string sweep_json_head(const Geometry& g, const Holes& h, double lo, double hi) {
  nlohmann::json j;
  j["geometry"] = parts_json(g, h);
  j["depth_range"] = {lo, hi};
  std::string text = j.dump(2);
  text.resize(text.size() - 2);  // "\n}"
  return text + ",\n  \"samples\": [";
}

std::string sweep_json_sample(const DepthResult& d, bool first) {
  const nlohmann::json j = {{"depth", d.depth}, {"tilts", depth_json(d)}};
  return (first ? "\n    " : ",\n    ") + indented(j.dump(2), 2);
}

std::string sweep_json(const Geometry& g, const Holes& h, double lo, double hi, int samples) {
  std::string text = sweep_json_head(g, h, lo, hi);
  bool first = true;
  sweep_depths(g, h, g.friction, lo, hi, samples, [&](const DepthResult& d) {
    text += sweep_json_sample(d, first);
    first = false;
  });
  return text += kSweepJsonTail;
}

// ---- rows (any number of pegs) ----

RowStatesResult row_states_at(const PartsFile& parts, double depth, std::optional<double> tilt) {
  RowStatesResult res;
  res.parts = parts;
  res.at = states_at_depth(parts.row, parts.friction, depth);
  if (tilt) {
    res.tilt = *tilt;
    res.fit = fit(parts.row, depth, *tilt);
    if (*tilt != 0) res.forming = forming_state(parts.row, parts.friction, *tilt);
  }
  return res;
}

bool has_chamfer(const Row& row) {
  return std::any_of(row.holes.begin(), row.holes.end(),
                     [](const RowHole& h) { return h.chamfer.width > 0; });
}

nlohmann::json row_sites_json(RowSiteSet set) {
  std::vector<std::string> names;
  for (int i = 0; i < kMaxRowSites; ++i)
    if ((set.bits >> i) & 1u) names.push_back(site_name(row_site_at(i)));
  return names;
}

namespace {

nlohmann::json row_tilt_json(const RowTiltState& r) {
  const RowLargestTilt& lt = r.largest;
  nlohmann::json j = tilt_keys(lt.tilt, lt.theta, lt.x0, row_sites_json(lt.active), r.state.mode, r.name,
                               lt.limit, r.wedging);
  j["bound"] = {site_name(lt.lower), site_name(lt.upper)};
  return j;
}

nlohmann::json row_depth_json(const RowDepthStates& d) {
  nlohmann::json tilts = nlohmann::json::array();
  for (const auto& t : d.tilts) tilts.push_back(row_tilt_json(t));
  return tilts;
}

}  // namespace

nlohmann::json row_parts_json(const PartsFile& p, bool chamfers_used) {
  nlohmann::json pegs = nlohmann::json::array(), holes = nlohmann::json::array();
  for (const RowPeg& peg : p.row.pegs) pegs.push_back({{"x", peg.x}, {"r", peg.r}});
  for (std::size_t i = 0; i < p.row.holes.size(); ++i) {
    const RowHole& h = p.row.holes[i];
    holes.push_back({{"x", h.x},
                     {"R", h.R},
                     {"c", h.R - p.row.pegs[i].r},
                     {"chamfer", h.chamfer.width},
                     {"chamfer_angle", h.chamfer.angle * 180 / std::numbers::pi}});
  }
  nlohmann::json j = {{"mu", p.friction.mu}, {"pegs", pegs}, {"holes", holes}};
  if (has_chamfer(p.row) && !chamfers_used) j["note"] = kSharpMouthsNote;
  return j;
}

nlohmann::json row_states_json(const RowStatesResult& r) {
  nlohmann::json j;
  j["parts"] = row_parts_json(r.parts);
  j["depth"] = r.at.depth;
  j["tilts"] = row_depth_json(r.at);
  if (r.fit) {
    const RowFit& f = *r.fit;
    j["fit"] = {{"tilt", r.tilt},
                {"empty", f.empty},
                {"in_hole", f.in_hole},
                {"lo", f.lo},
                {"hi", f.hi},
                {"lo_site", site_name(f.lo_site)},
                {"hi_site", site_name(f.hi_site)},
                {"at_lo", f.empty ? nlohmann::json::array() : row_sites_json(f.at_lo)},
                {"at_hi", f.empty ? nlohmann::json::array() : row_sites_json(f.at_hi)}};
  }
  if (r.forming) {
    const RowFormingState& f = *r.forming;
    const bool exists = f.depth.exists;
    j["forming"] = {{"tilt", r.tilt},
                    {"exists", exists},
                    {"depth", exists ? nlohmann::json(f.depth.l) : nlohmann::json()},
                    {"offset", exists ? nlohmann::json(f.depth.x0) : nlohmann::json()},
                    {"active", row_sites_json(f.depth.active)},
                    {"bound", exists ? nlohmann::json({site_name(f.depth.lower), site_name(f.depth.upper)})
                                     : nlohmann::json()},
                    {"mode", f.state.mode ? nlohmann::json(std::string(mode_name(*f.state.mode)))
                                          : nlohmann::json()},
                    {"name", f.name},
                    {"wedging", wedging_json(f.wedging)}};
  }
  return j;
}

// "depth_range" < "parts" < "samples": the samples come last, as above.
std::string row_sweep_json_head(const PartsFile& parts, double lo, double hi) {
  nlohmann::json j;
  j["parts"] = row_parts_json(parts);
  j["depth_range"] = {lo, hi};
  std::string text = j.dump(2);
  text.resize(text.size() - 2);  // "\n}"
  return text + ",\n  \"samples\": [";
}

std::string row_sweep_json_sample(const RowDepthStates& d, bool first) {
  const nlohmann::json j = {{"depth", d.depth}, {"tilts", row_depth_json(d)}};
  return (first ? "\n    " : ",\n    ") + indented(j.dump(2), 2);
}

std::string row_sweep_json(const PartsFile& parts, double lo, double hi, int samples) {
  std::string text = row_sweep_json_head(parts, lo, hi);
  bool first = true;
  sweep_depths(parts.row, parts.friction, lo, hi, samples, [&](const RowDepthStates& d) {
    text += row_sweep_json_sample(d, first);
    first = false;
  });
  return text += kSweepJsonTail;
}

}  // namespace dualpeg::io
