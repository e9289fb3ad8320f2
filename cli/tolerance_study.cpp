#include "tolerance_study.hpp"

#include <fmt/format.h>
#include <map>
#include <optional>
#include <toml++/toml.h>

#include "dualpeg/errors.hpp"
#include "support/json.hpp"
#include "support/output.hpp"

namespace dualpeg::cli {
namespace {

// Where an error is: "FILE:LINE: key".
struct At {
  const std::string* source;
  std::uint32_t line;
  std::string key;
  InputError error(const std::string& what) const {
    return InputError(fmt::format("{}:{}: {}: {}", *source, line, key, what));
  }
};

double number_of(const toml::node& node, const At& at, std::string_view what) {
  if (!(node.is_floating_point() || node.is_integer()))
    throw at.error(fmt::format("{} must be a number", what));
  return *node.value<double>();
}

std::pair<double, double> pair_of(const toml::node& node, const At& at, std::string_view what) {
  const toml::array* a = node.as_array();
  if (!a || a->size() != 2)
    throw at.error(fmt::format("{} must be a pair of numbers [lo, hi]", what));
  return {number_of((*a)[0], at, what), number_of((*a)[1], at, what)};
}

// One input: a number, or a table with `dist`.
Distribution read_law(const toml::node& node, const At& at) {
  if (node.is_floating_point() || node.is_integer()) {
    Distribution d = Distribution::fixed(*node.value<double>());
    try {
      d.validate();
    } catch (const InputError& e) {
      throw at.error(e.what());
    }
    return d;
  }
  const toml::table* t = node.as_table();
  if (!t) throw at.error("must be a number or a table { dist = ... }");
  std::map<std::string, const toml::node*, std::less<>> fields;
  for (const auto& [k, v] : *t) fields[std::string(k.str())] = &v;
  const auto take = [&](std::string_view name) -> const toml::node* {
    const auto it = fields.find(name);
    if (it == fields.end()) return nullptr;
    const toml::node* n = it->second;
    fields.erase(it);
    return n;
  };
  const auto need = [&](std::string_view name) -> const toml::node& {
    const toml::node* n = take(name);
    if (!n) throw at.error(fmt::format("missing '{}'", name));
    return *n;
  };
  const toml::node* dist_node = take("dist");
  if (!dist_node || !dist_node->is_string())
    throw at.error("a table input needs dist = \"fixed\" | \"normal\" | \"uniform\" | \"band\"");
  const std::string dist = *dist_node->value<std::string>();
  Distribution d;
  if (dist == "fixed") {
    d = Distribution::fixed(number_of(need("value"), at, "value"));
  } else if (dist == "normal") {
    const double mean = number_of(need("mean"), at, "mean");
    const double sd = number_of(need("sd"), at, "sd");
    if (const toml::node* tr = take("truncate")) {
      const auto [lo, hi] = pair_of(*tr, at, "truncate");
      d = Distribution::truncated_normal(mean, sd, lo, hi);
    } else {
      d = Distribution::normal(mean, sd);
    }
  } else if (dist == "uniform") {
    d = Distribution::uniform(number_of(need("lo"), at, "lo"), number_of(need("hi"), at, "hi"));
  } else if (dist == "band") {
    const double nominal = number_of(need("nominal"), at, "nominal");
    const toml::node* tol = take("tol");
    const toml::node* dev = take("dev");
    if ((tol != nullptr) == (dev != nullptr))
      throw at.error("a band needs either tol = t (for ±t) or dev = [lower, upper]");
    double lower, upper;
    if (tol) {
      const double t_half = number_of(*tol, at, "tol");
      if (!(t_half >= 0)) throw at.error(fmt::format("negative spread: tol = {}", t_half));
      lower = -t_half, upper = t_half;
    } else {
      std::tie(lower, upper) = pair_of(*dev, at, "dev");
      if (!(upper >= lower))
        throw at.error(fmt::format("negative spread: dev = [{}, {}] has upper < lower", lower, upper));
    }
    const toml::node* read = take("read");
    if (!read || !read->is_string())
      throw at.error("a band needs read = \"uniform\" or read = \"normal\" (t = 3 sd)");
    const std::string how = *read->value<std::string>();
    bool truncate = false;
    if (const toml::node* tr = take("truncate")) {
      if (!tr->is_boolean()) throw at.error("truncate must be true or false for a band");
      truncate = *tr->value<bool>();
    }
    if (how == "uniform") {
      if (truncate) throw at.error("truncate applies to read = \"normal\" only");
      d = Distribution::band_uniform(nominal, lower, upper);
    } else if (how == "normal") {
      d = Distribution::band_normal(nominal, lower, upper, truncate);
    } else {
      throw at.error(fmt::format("unknown reading read = \"{}\" (expected uniform or normal)", how));
    }
  } else {
    throw at.error(fmt::format(
        "unknown distribution '{}' (expected fixed, normal, uniform or band)", dist));
  }
  if (!fields.empty())
    throw at.error(fmt::format("unknown field '{}' for dist = \"{}\"", fields.begin()->first, dist));
  try {
    d.validate();
  } catch (const InputError& e) {
    throw at.error(e.what());
  }
  return d;
}

std::uint64_t count_of(const toml::node& node, const At& at) {
  if (!node.is_integer() || *node.value<std::int64_t>() < 0)
    throw at.error("must be an integer >= 0");
  return static_cast<std::uint64_t>(*node.value<std::int64_t>());
}

}  // namespace

Study parse_study_toml(std::string_view text, const std::string& source_name) {
  toml::table table;
  try {
    table = toml::parse(text, source_name);
  } catch (const toml::parse_error& e) {
    throw InputError(fmt::format("{}:{}: malformed TOML: {}", source_name, e.source().begin.line,
                                 e.description()));
  }
  Study st;
  // Which key gave each input, for the messages of the checks that follow.
  std::array<std::optional<At>, kInputs> given;
  const auto set = [&](Input i, const Distribution& d, const At& at) {
    auto& slot = given[static_cast<std::size_t>(index(i))];
    if (slot)
      throw at.error(fmt::format("{} is already given by '{}' (line {})", input_key(i), slot->key,
                                 slot->line));
    st.input(i) = d;
    slot = at;
  };
  for (const auto& [key_, node] : table) {
    const std::string key(key_.str());
    const At at{&source_name, node.source().begin.line, key};
    if (key == "name") {
      if (!node.is_string()) throw at.error("must be a string");
      st.name = *node.value<std::string>();
    } else if (key == "samples") {
      st.samples = count_of(node, at);
    } else if (key == "seed") {
      st.seed = count_of(node, at);
    } else if (key == "capture") {
      st.capture = number_of(node, at, "capture");
      if (!(st.capture >= 0)) throw at.error(fmt::format("must be >= 0 (got {})", st.capture));
    } else if (key == "depth_bins") {
      const auto b = count_of(node, at);
      if (b < 1 || b > 10000) throw at.error(fmt::format("must be in [1, 10000] (got {})", b));
      st.depth_bins = static_cast<int>(b);
    } else if (key == "compliance") {
      throw at.error(
          "the [compliance] table needs the insertion model (issue 13: dualpeg insert), which is "
          "not wired into tolerance studies yet; remove it for a geometry-only study");
    } else if (key == "wrench") {
      const toml::table* w = node.as_table();
      if (!w) throw at.error("must be a table [wrench] with X and Y");
      for (const auto& [wk, wv] : *w) {
        const std::string k(wk.str());
        const At wat{&source_name, wv.source().begin.line, "wrench." + k};
        if (k == "X") set(Input::WrenchX, read_law(wv, wat), wat);
        else if (k == "Y") set(Input::WrenchY, read_law(wv, wat), wat);
        else throw wat.error("unknown key (expected X = Fx/Fz and Y = M/(r Fz))");
      }
      if (!given[static_cast<std::size_t>(index(Input::WrenchX))] ||
          !given[static_cast<std::size_t>(index(Input::WrenchY))])
        throw at.error("[wrench] needs both X and Y");
      st.has_wrench = true;
    } else {
      // Inputs: their own keys, or a diameter form halved to the radius.
      std::optional<Input> direct;
      for (int k = 0; k < kInputs; ++k)
        if (key == input_key(static_cast<Input>(k)) && k != index(Input::WrenchX) &&
            k != index(Input::WrenchY))
          direct = static_cast<Input>(k);
      if (direct) {
        set(*direct, read_law(node, at), at);
      } else if (key == "d1" || key == "d2" || key == "D1" || key == "D2") {
        const Input i = key == "d1" ? Input::R1Peg
                        : key == "d2" ? Input::R2Peg
                        : key == "D1" ? Input::R1Hole
                                      : Input::R2Hole;
        set(i, read_law(node, at).scaled(0.5), at);
      } else if (key == "d" || key == "D") {
        const Distribution r = read_law(node, at).scaled(0.5);
        set(key == "d" ? Input::R1Peg : Input::R1Hole, r, at);
        set(key == "d" ? Input::R2Peg : Input::R2Hole, r, at);
      } else {
        throw at.error(
            "unknown key (expected name, samples, seed, capture, depth_bins, sp, sh, d | d1 d2 | "
            "r1 r2, D | D1 D2 | R1 R2, mu, eps0, theta0, depth, [wrench])");
      }
    }
  }
  for (Input i : {Input::Sp, Input::Sh, Input::R1Peg, Input::R2Peg, Input::R1Hole, Input::R2Hole,
                  Input::Mu, Input::Depth})
    if (!given[static_cast<std::size_t>(index(i))])
      throw InputError(fmt::format("{}: missing key '{}'{}", source_name, input_key(i),
                                   i == Input::R1Peg || i == Input::R2Peg     ? " (or d, d1/d2)"
                                   : i == Input::R1Hole || i == Input::R2Hole ? " (or D, D1/D2)"
                                                                              : ""));
  for (Input i : {Input::Eps0, Input::Theta0, Input::WrenchX, Input::WrenchY})
    if (!given[static_cast<std::size_t>(index(i))]) st.input(i) = Distribution::fixed(0.0);
  // The study-wide checks, with the line of the field they name.
  try {
    validate(st);
  } catch (const InputError& e) {
    const std::string what = e.what();
    for (int k = 0; k < kInputs; ++k) {
      const auto& at = given[static_cast<std::size_t>(k)];
      const std::string prefix = std::string(input_key(static_cast<Input>(k))) + ": ";
      if (at && what.rfind(prefix, 0) == 0)
        throw at->error(what.substr(prefix.size()));
    }
    throw InputError(fmt::format("{}: {}", source_name, what));
  }
  return st;
}

Study read_study_file(const std::string& path) { return parse_study_toml(read_file(path), path); }

namespace {

nlohmann::json law_json(const Distribution& d) {
  using K = Distribution::Kind;
  nlohmann::json j;
  switch (d.kind) {
    case K::Fixed: j = {{"dist", "fixed"}, {"value", d.value}}; break;
    case K::Uniform: j = {{"dist", "uniform"}, {"lo", d.lo}, {"hi", d.hi}}; break;
    case K::Normal:
      j = {{"dist", "normal"}, {"mean", d.mean}, {"sd", d.sd}};
      if (d.truncated) j["truncate"] = {d.lo, d.hi};
      break;
  }
  j["given_as"] = d.origin;
  return j;
}

template <class A>
nlohmann::json counts(const A& a) {
  nlohmann::json j = nlohmann::json::array();
  for (auto c : a) j.push_back(c);
  return j;
}

}  // namespace

nlohmann::json study_json(const Study& st) {
  nlohmann::json inputs = nlohmann::json::object();
  for (int k = 0; k < kInputs; ++k) {
    const auto i = static_cast<Input>(k);
    if ((i == Input::WrenchX || i == Input::WrenchY) && !st.has_wrench) continue;
    inputs[std::string(input_key(i))] = law_json(st.input(i));
  }
  return {{"name", st.name},
          {"capture", st.capture},
          {"depth_bins", st.depth_bins},
          {"wrench", st.has_wrench},
          {"inputs", inputs}};
}

nlohmann::json tally_json(const Tally& t) {
  nlohmann::json by_bin = nlohmann::json::array();
  for (const auto& input : t.by_bin) {
    nlohmann::json bins = nlohmann::json::array();
    for (const auto& b : input) bins.push_back(counts(b));
    by_bin.push_back(bins);
  }
  return {{"samples", t.samples},
          {"outcomes", counts(t.outcomes)},
          {"no_entry", counts(t.no_entry)},
          {"two_points", t.two_points},
          {"two_point_min", t.two_point_min},
          {"two_point_max", t.two_point_max},
          {"depth_wedges", counts(t.depth_wedges)},
          {"depth_no_wedge", counts(t.depth_no_wedge)},
          {"depth_target", counts(t.depth_target)},
          {"by_bin", by_bin}};
}

Tally tally_from_json(const nlohmann::json& j, int depth_bins, const std::string& source) {
  Tally t(depth_bins);
  try {
    const auto fill = [&](const nlohmann::json& a, auto& out, const char* what) {
      if (!a.is_array() || a.size() != out.size())
        throw InputError(fmt::format("{}: tally.{} must have {} counts", source, what, out.size()));
      for (std::size_t k = 0; k < out.size(); ++k) out[k] = a.at(k).get<std::uint64_t>();
    };
    t.samples = j.at("samples").get<std::uint64_t>();
    fill(j.at("outcomes"), t.outcomes, "outcomes");
    fill(j.at("no_entry"), t.no_entry, "no_entry");
    t.two_points = j.at("two_points").get<std::uint64_t>();
    t.two_point_min = j.at("two_point_min").get<double>();
    t.two_point_max = j.at("two_point_max").get<double>();
    fill(j.at("depth_wedges"), t.depth_wedges, "depth_wedges");
    fill(j.at("depth_no_wedge"), t.depth_no_wedge, "depth_no_wedge");
    fill(j.at("depth_target"), t.depth_target, "depth_target");
    const auto& by_bin = j.at("by_bin");
    if (!by_bin.is_array() || by_bin.size() != t.by_bin.size())
      throw InputError(fmt::format("{}: tally.by_bin must have {} inputs", source, t.by_bin.size()));
    for (std::size_t i = 0; i < t.by_bin.size(); ++i) {
      if (!by_bin[i].is_array() || by_bin[i].size() != t.by_bin[i].size())
        throw InputError(fmt::format("{}: tally.by_bin[{}] must have {} bins", source, i, kBins));
      for (std::size_t b = 0; b < t.by_bin[i].size(); ++b) fill(by_bin[i][b], t.by_bin[i][b], "by_bin");
    }
  } catch (const nlohmann::json::exception& e) {
    throw InputError(fmt::format("{}: not a tolerance partial: {}", source, e.what()));
  }
  return t;
}

nlohmann::json report_json(const Study& st, std::uint64_t samples, std::uint64_t seed,
                           const Tally& t, const Summary& s) {
  const auto rate_json = [](const OutcomeRate& r) {
    return nlohmann::json{{"count", r.count},
                          {"probability", r.probability},
                          {"wilson95", {r.wilson95.lo, r.wilson95.hi}}};
  };
  nlohmann::json outcomes = nlohmann::json::object();
  for (const auto& r : s.outcomes)  // jams only when a wrench says what is applied
    if (r.outcome != Outcome::Jams || st.has_wrench)
      outcomes[std::string(outcome_name(r.outcome))] = rate_json(r);
  nlohmann::json no_entry = nlohmann::json::object();
  for (NoEntry r : {NoEntry::Parts, NoEntry::Offset, NoEntry::Tilt})
    no_entry[std::string(no_entry_name(r))] = s.no_entry[static_cast<std::size_t>(r) - 1];
  nlohmann::json quantiles = nlohmann::json::object();
  for (const auto& [p, depth] : s.wedging_free_quantiles) quantiles[fmt::format("{}", p)] = depth;
  nlohmann::json sensitivity = nlohmann::json::array();
  for (const auto& in : s.sensitivity) {
    nlohmann::json by = nlohmann::json::object();
    for (Outcome o : kAllOutcomes)
      by[std::string(outcome_name(o))] = in.by_outcome[static_cast<std::size_t>(index(o))];
    nlohmann::json bins = nlohmann::json::array();
    for (const auto& b : in.bins) {
      nlohmann::json oc = nlohmann::json::object();
      for (Outcome o : kAllOutcomes)
        oc[std::string(outcome_name(o))] = b.outcomes[static_cast<std::size_t>(index(o))];
      bins.push_back({{"lo", number(b.lo)}, {"hi", number(b.hi)}, {"samples", b.samples},
                      {"outcomes", oc}});
    }
    sensitivity.push_back({{"input", input_key(in.input)},
                           {"failure_index", in.failure},
                           {"index", by},
                           {"deciles", bins}});
  }
  return {
      {"study", study_json(st)},
      {"samples", samples},
      {"seed", seed},
      {"outcomes", outcomes},
      {"failure", rate_json(s.failure)},
      {"does_not_enter", no_entry},
      {"two_point_depth",
       {{"samples", t.two_points},
        {"min", t.two_points ? number(t.two_point_min) : nlohmann::json(nullptr)},
        {"max", t.two_points ? number(t.two_point_max) : nlohmann::json(nullptr)},
        {"range", {0.0, st.depth_range()}},
        {"wedges", counts(t.depth_wedges)},
        {"no_wedge", counts(t.depth_no_wedge)}}},
      {"wedging_free_depth", {{"quantiles", quantiles}, {"resolution", s.resolution}}},
      {"sensitivity",
       {{"method",
         "first-order index Var(E[Y|decile of input])/Var(Y) from decile counts, adjusted for "
         "its null expectation (B-1)/(N-1)"},
        {"failure", "does-not-enter or jams or wedges"},
        {"ranking", sensitivity}}}};
}

std::string report_text(const Study& st, std::uint64_t samples, std::uint64_t seed,
                        const Tally& t, const Summary& s) {
  std::string out = fmt::format("tolerance study{}: {} samples, seed {}\n",
                                st.name.empty() ? "" : " '" + st.name + "'", samples, seed);
  out += "outcome           count        probability  95% Wilson interval\n";
  const auto row = [&](std::string_view name, const OutcomeRate& r) {
    out += fmt::format("{:<16} {:>10}  {:>12.6g}   [{:.6g}, {:.6g}]\n", name, r.count,
                       r.probability, r.wilson95.lo, r.wilson95.hi);
  };
  for (const auto& r : s.outcomes)
    if (r.outcome != Outcome::Jams || st.has_wrench) row(outcome_name(r.outcome), r);
  row("failure (dne+jam+wedge)", s.failure);
  out += fmt::format("does not enter: parts {}, offset {}, tilt {}\n", s.no_entry[0], s.no_entry[1],
                     s.no_entry[2]);
  if (t.two_points)
    out += fmt::format("two-point contact: {} samples, depth {:.6g} .. {:.6g}\n", t.two_points,
                       t.two_point_min, t.two_point_max);
  if (!s.wedging_free_quantiles.empty()) {
    out += "wedging-free depth quantiles:";
    for (const auto& [p, d] : s.wedging_free_quantiles) out += fmt::format(" q{}={:.4g}", p, d);
    out += fmt::format(" (resolution {:.3g})\n", s.resolution);
  }
  if (!s.sensitivity.empty()) {
    out += "sensitivity of failure (first-order index on deciles, largest first):\n";
    for (const auto& in : s.sensitivity)
      out += fmt::format("  {:<8} {:>8.4f}   ({})\n", input_key(in.input), in.failure,
                         input_title(in.input));
  }
  return out;
}

}  // namespace dualpeg::cli
