// The study file of a row of pegs and its report (tolerance_study.hpp:
// parse_any_study_toml, row_report_json, row_report_text).
#include <fmt/format.h>
#include <map>
#include <toml++/toml.h>

#include "dualpeg/errors.hpp"
#include "dualpeg/io/json.hpp"
#include "dualpeg/io/tolerance_study.hpp"
#include "dualpeg/parse.hpp"
#include "study_toml.hpp"

namespace dualpeg::io {
namespace {

using namespace study_toml;

// Why a key of a study of two pegs is refused beside [[peg]] entries.
std::optional<std::string> pair_key_refusal(std::string_view key) {
  for (std::string_view k : {"sp", "sh", "d", "d1", "d2", "r1", "r2", "D", "D1", "D2", "R1", "R2"})
    if (key == k)
      return std::string(
          "a key of a study of two pegs; a row study gives each [[peg]] its x and r and each "
          "[[hole]] its x and R");
  for (std::string_view k : {"eps0", "theta0", "capture", "wrench", "compliance"})
    if (key == k)
      return std::string(
          "insertion of rows is not yet available: a row study is geometry only (the state reached "
          "at its depth and whether it can wedge), without the robot's error, a wrench or a "
          "[compliance]");
  if (key == "depth_bins")
    return std::string("a row study has no depth histogram: it judges the state at its depth");
  return std::nullopt;
}

struct RowReader {
  const std::string& source;
  std::map<std::string, std::uint32_t, std::less<>> lines;  // field → the line it was given on

  At at(std::uint32_t line, std::string key) const { return At{&source, line, std::move(key)}; }
  Distribution law(const toml::node& node, const std::string& field) {
    lines[field] = node.source().begin.line;
    return read_law(node, at(node.source().begin.line, field));
  }
  // The tables of [[kind]]: each entry's laws by key, in order.
  std::vector<std::map<std::string, Distribution>> entries(const toml::node& node, const std::string& kind,
                                                           std::initializer_list<std::string_view> keys) {
    const toml::array* array = node.as_array();
    if (!array) throw at(node.source().begin.line, kind).error(fmt::format("must be an array of tables [[{}]]", kind));
    lines[kind] = node.source().begin.line;
    std::vector<std::map<std::string, Distribution>> out;
    for (std::size_t i = 0; i < array->size(); ++i) {
      const toml::node& item = (*array)[i];
      const std::string name = fmt::format("{}{}", kind, i + 1);
      const toml::table* table = item.as_table();
      if (!table) throw at(item.source().begin.line, name).error(fmt::format("must be a table [[{}]]", kind));
      auto& laws = out.emplace_back();
      for (const auto& [k_, v] : *table) {
        const std::string k(k_.str());
        const std::string field = name + "." + echo(k);
        if (std::find(keys.begin(), keys.end(), k) != keys.end()) {
          laws[k] = law(v, field);
        } else if (kind == "hole" && (k == "chamfer" || k == "chamfer_angle")) {
          throw at(k_.source().begin.line, field)
              .error("a row study is geometry only: its kinematics treat every mouth as sharp, so a "
                     "chamfer would be ignored (leave it out)");
        } else {
          throw at(k_.source().begin.line, name)
              .error(fmt::format("unknown key '{}' (expected {})", echo(k), fmt::join(keys, ", ")));
        }
      }
      for (std::string_view k : keys)
        if (!laws.count(std::string(k)))
          throw at(item.source().begin.line, fmt::format("{}.{}", name, k)).error("missing");
    }
    return out;
  }
};

RowStudy parse_row_table(const toml::table& table, const std::string& source) {
  RowReader in{source, {}};
  std::optional<Distribution> mu, depth;
  std::vector<std::map<std::string, Distribution>> pegs, holes;
  std::string name;
  std::optional<std::uint64_t> samples, seed;
  for (const auto& [key_, node] : table) {
    const std::string key(key_.str());
    const At at = in.at(node.source().begin.line, echo(key));
    if (key == "name" || key == "description" || key == "source") {
      if (!node.is_string()) throw at.error("must be a string");
      if (key == "name") name = *node.value<std::string>();
    } else if (key == "samples") {
      samples = whole_of(node, at, 1, kMaxSamples);
    } else if (key == "seed") {
      seed = whole_of(node, at, 0, std::numeric_limits<std::uint64_t>::max());
    } else if (key == "mu") {
      mu = in.law(node, "mu");
    } else if (key == "depth") {
      depth = in.law(node, "depth");
    } else if (key == "peg") {
      pegs = in.entries(node, "peg", {"x", "r"});
    } else if (key == "hole") {
      holes = in.entries(node, "hole", {"x", "R"});
    } else if (const auto why = pair_key_refusal(key)) {
      throw at.error(*why);
    } else {
      throw at.error("unknown key (expected name, samples, seed, mu, depth, [[peg]] x r, [[hole]] x R)");
    }
  }
  const auto line_of = [&](const std::string& field) {
    const auto it = in.lines.find(field);
    return it == in.lines.end() ? std::string() : fmt::format("{}:", it->second);
  };
  const auto fail = [&](const std::string& field, const std::string& rest) {
    return InputError(fmt::format("{}:{} {}{}", source, line_of(field), field, rest));
  };
  if (pegs.empty()) throw fail("peg", ": a row study needs [[peg]] entries (none given)");
  if (pegs.size() > static_cast<std::size_t>(kMaxPegs))
    throw fail("peg", fmt::format(": at most {} pegs (got {})", kMaxPegs, pegs.size()));
  if (holes.size() != pegs.size())
    throw fail(holes.empty() ? "peg" : "hole",
               fmt::format(": one [[hole]] a [[peg]] is needed ({} holes for {} pegs)", holes.size(), pegs.size()));
  if (!mu) throw fail("mu", ": missing (the friction coefficient: a number or a law)");
  if (!depth) throw fail("depth", ": missing (the depth at which the state is judged: a number or a law)");
  RowStudy st = row_study(static_cast<int>(pegs.size()));
  st.name = name;
  if (samples) st.samples = *samples;
  if (seed) st.seed = *seed;
  for (int i = 0; i < st.pegs; ++i) {
    const auto k = static_cast<std::size_t>(i);
    st.inputs[st.peg_x(i)] = pegs[k].at("x");
    st.inputs[st.peg_r(i)] = pegs[k].at("r");
    st.inputs[st.hole_x(i)] = holes[k].at("x");
    st.inputs[st.hole_R(i)] = holes[k].at("R");
  }
  st.inputs[st.mu()] = *mu;
  st.inputs[st.depth()] = *depth;
  try {
    validate(st);
  } catch (const InputError& e) {
    if (e.field().empty()) throw InputError(fmt::format("{}: {}", source, e.what()));
    throw fail(e.field(), std::string(e.what()).substr(e.field().size()));
  }
  return st;
}

}  // namespace

AnyStudy parse_any_study_toml(std::string_view text, const std::string& source_name) {
  const toml::table table = study_toml::parse_table(text, source_name);
  if (table.contains("peg") || table.contains("hole")) return parse_row_table(table, source_name);
  return parse_study_table(table, source_name);
}

nlohmann::json row_study_json(const RowStudy& st) {
  nlohmann::json inputs = nlohmann::json::object();
  for (std::size_t k = 0; k < st.inputs.size(); ++k)
    inputs[row_input_name(static_cast<int>(k), st.pegs)] = law_json(st.inputs[k]);
  return {{"name", st.name}, {"kind", "row"}, {"pegs", st.pegs}, {"inputs", inputs}};
}

namespace {

nlohmann::json rate_json(const RowOutcomeRate& r) {
  return {{"count", r.count}, {"probability", r.probability}, {"wilson95", {r.wilson95.lo, r.wilson95.hi}}};
}

template <class Of>
nlohmann::json by_outcome(const Of& of) {
  nlohmann::json j = nlohmann::json::object();
  for (RowOutcome o : kAllRowOutcomes) j[std::string(outcome_name(o))] = of[static_cast<std::size_t>(index(o))];
  return j;
}

// The states reached at one tilt sign, most frequent first (ties by site set).
std::vector<std::pair<std::uint64_t, std::array<std::uint64_t, 2>>> ranked(const RowTally::Tilt& t) {
  std::vector<std::pair<std::uint64_t, std::array<std::uint64_t, 2>>> v(t.states.begin(), t.states.end());
  std::stable_sort(v.begin(), v.end(), [](const auto& a, const auto& b) { return a.second[0] > b.second[0]; });
  return v;
}

constexpr std::array<std::string_view, 2> kTiltNames = {"+", "-"};

}  // namespace

nlohmann::json row_report_json(const RowStudy& st, std::uint64_t samples, std::uint64_t seed, const RowTally& t,
                               const RowSummary& s) {
  nlohmann::json outcomes = nlohmann::json::object();
  for (const auto& r : s.outcomes) outcomes[std::string(outcome_name(r.outcome))] = rate_json(r);
  nlohmann::json tilts = nlohmann::json::array();
  for (std::size_t k = 0; k < 2; ++k) {
    const RowTally::Tilt& tt = t.tilts[k];
    nlohmann::json limits = nlohmann::json::object();
    for (TiltLimit l : {TiltLimit::Contact, TiltLimit::LeavesHole, TiltLimit::SearchLimit})
      limits[std::string(tilt_limit_name(l))] = tt.limits[static_cast<std::size_t>(l)];
    nlohmann::json states = nlohmann::json::array();
    for (const auto& [bits, c] : ranked(tt)) {
      nlohmann::json sites = nlohmann::json::array();
      for (int i = 0; i < 4 * st.pegs; ++i)
        if ((bits >> i) & 1u) sites.push_back(site_name(row_site_at(i)));
      states.push_back({{"active", sites}, {"count", c[0]}, {"can_wedge", c[1]}});
    }
    tilts.push_back({{"tilt", kTiltNames[k]}, {"limits", limits}, {"wedges", rate_json(s.tilt_wedges[k])},
                     {"states", states}});
  }
  nlohmann::json ranking = nlohmann::json::array();
  for (const auto& in : s.sensitivity) {
    nlohmann::json bins = nlohmann::json::array();
    for (const auto& b : in.bins)
      bins.push_back({{"lo", number(b.lo)}, {"hi", number(b.hi)}, {"samples", b.samples},
                      {"outcomes", by_outcome(b.outcomes)}});
    ranking.push_back({{"input", row_input_name(in.input, st.pegs)},
                       {"failure_index", in.failure},
                       {"index", by_outcome(in.by_outcome)},
                       {"deciles", bins}});
  }
  return {{"study", row_study_json(st)},
          {"samples", samples},
          {"seed", seed},
          {"outcomes", outcomes},
          {"failure", rate_json(s.failure)},
          {"does_not_enter", {{"parts", t.outcomes[static_cast<std::size_t>(index(RowOutcome::DoesNotEnter))]}}},
          {"tilts", tilts},
          {"sensitivity",
           {{"method",
             "first-order index Var(E[Y|decile of input])/Var(Y) from decile counts, adjusted for "
             "its null expectation (B-1)/(N-1)"},
            {"failure", "does-not-enter or wedges"},
            {"ranked_by", "failure_index"},
            {"ranking", ranking}}}};
}

std::string row_report_text(const RowStudy& st, std::uint64_t samples, std::uint64_t seed, const RowTally& t,
                            const RowSummary& s) {
  std::string out = fmt::format("tolerance study of a row of {} peg{}{}: {} samples, seed {}\n", st.pegs, st.pegs == 1 ? "" : "s",
                                st.name.empty() ? "" : " '" + echo(st.name, st.name.size()) + "'", samples, seed);
  out += fmt::format("{:<23} {:>10}  {:>12}   {}\n", "outcome", "count", "probability", "95% Wilson interval");
  const auto row = [&](std::string_view name, const RowOutcomeRate& r) {
    out += fmt::format("{:<23} {:>10}  {:>12.6g}   [{:.6g}, {:.6g}]\n", name, r.count, r.probability,
                       r.wilson95.lo, r.wilson95.hi);
  };
  for (const auto& r : s.outcomes) row(outcome_name(r.outcome), r);
  row("failure (dne+wedge)", s.failure);
  for (std::size_t k = 0; k < 2; ++k) {
    const RowTally::Tilt& tt = t.tilts[k];
    out += fmt::format("tilt {}: contact {}, leaves-hole {}, search-limit {}; can wedge {}\n", kTiltNames[k],
                       tt.limits[0], tt.limits[1], tt.limits[2], tt.wedges);
    const auto states = ranked(tt);
    for (std::size_t i = 0; i < std::min<std::size_t>(states.size(), 5); ++i)
      out += fmt::format("  {:>10}  (can wedge {:>10})  {}\n", states[i].second[0], states[i].second[1],
                         states[i].first ? site_names(RowSiteSet{states[i].first}) : "no contact");
    if (states.size() > 5) out += fmt::format("  ... {} more states (--json lists them all)\n", states.size() - 5);
  }
  if (!s.sensitivity.empty()) {
    out += "sensitivity of failure (first-order index on deciles, largest first):\n";
    for (const auto& in : s.sensitivity)
      out += fmt::format("  {:<10} {:>8.4f}\n", row_input_name(in.input, st.pegs), in.failure);
  }
  return out;
}

}  // namespace dualpeg::io
