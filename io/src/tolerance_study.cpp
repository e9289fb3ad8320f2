#include "dualpeg/io/tolerance_study.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <set>
#include <toml++/toml.h>

#include "dualpeg/errors.hpp"
#include "dualpeg/io/files.hpp"
#include "dualpeg/io/json.hpp"
#include "dualpeg/io/tolerance_run.hpp"
#include "dualpeg/parse.hpp"
#include "study_toml.hpp"

namespace dualpeg::io {
namespace study_toml {

InputError At::error(const std::string& what) const {
  return InputError(fmt::format("{}:{}: {}: {}", *source, line, key, what));
}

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
    throw at.error(fmt::format("a table input needs dist = \"{}\" | \"band\"",
                               fmt::join(kLawNames, "\" | \"")));
  const std::string dist = *dist_node->value<std::string>();
  // The laws of tolerance_laws.hpp, each reading its own keys; a band is read here.
  const LawReader fields_of_law{
      [&](std::string_view key) { return number_of(need(key), at, key); },
      [&](std::string_view key) -> std::optional<std::pair<double, double>> {
        if (const toml::node* n = take(key)) return pair_of(*n, at, key);
        return std::nullopt;
      }};
  Distribution d;
  if (auto law = dualpeg::read_law(dist, fields_of_law)) {
    d = std::move(*law);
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
    throw at.error(fmt::format("unknown distribution '{}' (expected {} or band)", dist,
                               fmt::join(kLawNames, ", ")));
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

// A whole number in [lo, hi] (docs/tolerance.md): a TOML integer,
// a float that is whole (1e6) up to 2^53 (beyond, a float is not the number
// written), or a string read by the number grammar, exactly
// ("18446744073709551615", "1e6"; parse.hpp: parse_whole). One message with
// the flags' (whole_range_error), naming FILE:LINE: key.
std::uint64_t whole_of(const toml::node& node, const At& at, std::uint64_t lo, std::uint64_t hi) {
  const std::string what = fmt::format("{}:{}: {}:", *at.source, at.line, at.key);
  if (node.is_string()) return parse_whole(*node.value<std::string>(), what, lo, hi);
  if (node.is_integer()) {
    const std::int64_t v = *node.value<std::int64_t>();
    if (v < 0 || static_cast<std::uint64_t>(v) < lo || static_cast<std::uint64_t>(v) > hi)
      throw whole_range_error(what, lo, hi, fmt::format("{}", v));
    return static_cast<std::uint64_t>(v);
  }
  if (node.is_floating_point()) {
    const double v = *node.value<double>();
    constexpr double kExact = 9007199254740992.0;  // 2^53: every whole number up to here is a double
    if (v == std::floor(v) && v > kExact && static_cast<double>(hi) > kExact)
      throw at.error(fmt::format("the float {} is above 2^53, where a float is not the number "
                                 "written: give it as an integer or a string (\"1e19\")", v));
    if (!(v == std::floor(v) && v >= static_cast<double>(lo) && v <= static_cast<double>(hi) &&
          v <= kExact))
      throw whole_range_error(what, lo, hi, fmt::format("{}", v));
    return static_cast<std::uint64_t>(v);
  }
  throw at.error("must be a whole number (an integer, or a string of the number grammar: \"1e6\")");
}

// TOML's integers are 64-bit signed, a seed is any uint64: a bare top-level
// `seed = DIGITS` (or samples) that toml++ refuses at `line` is read again as
// the string of its digits, which whole_of reads exactly. The text with that
// line's value quoted, or nullopt when the line is not of that form.
std::optional<std::string> quote_wide_count(std::string_view text, std::uint32_t line) {
  std::size_t begin = 0;  // of the line
  for (std::uint32_t l = 1; l < line; ++l) {
    const std::size_t newline = text.find('\n', begin);
    if (newline == std::string_view::npos) return std::nullopt;
    begin = newline + 1;
  }
  const std::string_view row = text.substr(begin, text.find('\n', begin) - begin);
  const auto blanks = [&](std::size_t i) {
    while (i < row.size() && (row[i] == ' ' || row[i] == '\t')) ++i;
    return i;
  };
  const auto digits = [&](std::size_t i) {
    while (i < row.size() && row[i] >= '0' && row[i] <= '9') ++i;
    return i;
  };
  std::size_t i = blanks(0);
  const std::string_view key = row.substr(i).starts_with("seed") ? "seed" : "samples";
  if (!row.substr(i).starts_with(key)) return std::nullopt;
  i = blanks(i + key.size());
  if (i == row.size() || row[i] != '=') return std::nullopt;
  const std::size_t first = blanks(i + 1), last = digits(first), after = blanks(last);
  // 19 digits or more: a shorter integer cannot be beyond 2^63 - 1.
  if (last - first < 19 || (after < row.size() && row[after] != '#' && row.substr(after) != "\r"))
    return std::nullopt;
  const std::size_t at = begin + first, to = begin + last;
  return fmt::format("{}\"{}\"{}", text.substr(0, at), text.substr(at, to - at), text.substr(to));
}

toml::table parse_table(std::string_view text, const std::string& source_name) {
  try {
    return toml::parse(text, source_name);
  } catch (const toml::parse_error& e) {
    const auto quoted = quote_wide_count(text, e.source().begin.line);
    if (!quoted)
      throw InputError(fmt::format("{}:{}: malformed TOML: {}", source_name, e.source().begin.line,
                                   e.description()));
    return parse_table(*quoted, source_name);
  }
}

}  // namespace study_toml

using namespace study_toml;

namespace {

// [compliance]: the insertion each sample runs (tolerance.hpp: StudyCompliance).
// Each key is read here; the ranges are validate(Study)'s ("compliance.KEY: ...").
StudyCompliance read_compliance(const toml::node& node, const At& at) {
  const toml::table* t = node.as_table();
  if (!t) throw at.error("must be a table [compliance] with kx, ktheta, lc, chamfer, force_max");
  StudyCompliance c;
  bool kx = false, ktheta = false, lc = false, force_max = false;
  for (const auto& [k_, v] : *t) {
    const std::string k(k_.str());
    const At kat{at.source, v.source().begin.line, "compliance." + k};
    const auto whole = [&, &v = v](int lo, int hi) {  // clang 14 cannot capture a structured binding
      return static_cast<int>(whole_of(v, kat, static_cast<std::uint64_t>(lo), static_cast<std::uint64_t>(hi)));
    };
    if (k == "kx") c.kx = number_of(v, kat, "kx"), kx = true;
    else if (k == "ktheta") c.ktheta = number_of(v, kat, "ktheta"), ktheta = true;
    else if (k == "lc") c.lc = number_of(v, kat, "lc"), lc = true;
    else if (k == "chamfer") c.chamfer_width = number_of(v, kat, "chamfer");
    else if (k == "chamfer_angle") c.chamfer_angle = number_of(v, kat, "chamfer_angle") * std::numbers::pi / 180;
    else if (k == "steps") c.steps = whole(1, 100000);
    else if (k == "force_max") c.force_max = number_of(v, kat, "force_max"), force_max = true;
    else if (k == "force_bins") c.force_bins = whole(1, 10000);
    else
      throw kat.error("unknown key (expected kx, ktheta, lc, chamfer, chamfer_angle (deg), steps, "
                      "force_max, force_bins)");
  }
  for (auto [given, key] : {std::pair{kx, "kx"}, {ktheta, "ktheta"}, {lc, "lc"}, {force_max, "force_max"}})
    if (!given)
      throw at.error(fmt::format(
          "missing key '{}'{}", key,
          std::string_view(key) == "force_max"
              ? " (the upper end of the peak-force histogram: its bins are fixed before sampling so "
                "that shards merge exactly; peaks above it are counted apart)"
              : ""));
  return c;
}

}  // namespace

Study parse_study_toml(std::string_view text, const std::string& source_name) {
  return parse_study_table(parse_table(text, source_name), source_name);
}

Study parse_study_table(const toml::table& table, const std::string& source_name) {
  Study st;
  // Which key gave each input, for the messages of the checks that follow.
  std::array<std::optional<At>, kInputs> given;
  std::optional<At> compliance_at;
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
      st.samples = whole_of(node, at, 1, kMaxSamples);
    } else if (key == "seed") {
      st.seed = whole_of(node, at, 0, std::numeric_limits<std::uint64_t>::max());
    } else if (key == "capture") {
      st.capture = number_of(node, at, "capture");
      if (!(st.capture >= 0)) throw at.error(fmt::format("must be >= 0 (got {})", st.capture));
    } else if (key == "depth_bins") {
      st.depth_bins = static_cast<int>(whole_of(node, at, 1, 10000));
    } else if (key == "compliance") {
      compliance_at = at;
      st.compliance = read_compliance(node, at);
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
      } else if (key == "peg" || key == "hole") {
        // parse_any_study_toml reads a row study; what reads only a study of two pegs says so.
        throw at.error(std::string(kRowStudyNotHere));
      } else {
        throw at.error(
            "unknown key (expected name, samples, seed, capture, depth_bins, sp, sh, d | d1 d2 | "
            "r1 r2, D | D1 D2 | R1 R2, mu, eps0, theta0, depth, [wrench], [compliance])");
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
    if (compliance_at && what.rfind("compliance.", 0) == 0)
      throw InputError(fmt::format("{}:{}: {}", source_name, compliance_at->line, what));
    throw InputError(fmt::format("{}: {}", source_name, what));
  }
  return st;
}

Study read_study_file(const std::string& path) { return parse_study_toml(read_file(path), path); }

nlohmann::json study_toml::law_json(const Distribution& d) {
  nlohmann::json j = {{"dist", d.name()}, {"given_as", d.origin}};
  d.write({[&](std::string_view key, double v) { j[std::string(key)] = v; },
           [&](std::string_view key, double lo, double hi) { j[std::string(key)] = {lo, hi}; }});
  return j;
}

namespace {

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
  nlohmann::json j = {{"name", st.name},
                       {"capture", st.capture},
                       {"depth_bins", st.depth_bins},
                       {"wrench", st.has_wrench},
                       {"inputs", inputs}};
  if (st.compliance) {
    const StudyCompliance& c = *st.compliance;
    j["compliance"] = {{"kx", c.kx},
                       {"ktheta", c.ktheta},
                       {"lc", c.lc},
                       {"chamfer", c.chamfer_width},
                       {"chamfer_angle_deg", c.chamfer_angle * 180 / std::numbers::pi},
                       {"steps", c.steps},
                       {"force_max", c.force_max},
                       {"force_bins", c.force_bins}};
  }
  return j;
}

// by_bin[input][decile] → counts, as nested arrays.
template <class A>
nlohmann::json decile_counts(const A& by_input) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& input : by_input) {
    nlohmann::json bins = nlohmann::json::array();
    for (const auto& b : input) bins.push_back(counts(b));
    j.push_back(bins);
  }
  return j;
}

nlohmann::json tally_json(const Tally& t) {
  nlohmann::json j = {{"samples", t.samples},
                      {"outcomes", counts(t.outcomes)},
                      {"no_entry", counts(t.no_entry)},
                      {"two_points", t.two_points},
                      {"two_point_min", t.two_point_min},
                      {"two_point_max", t.two_point_max},
                      {"depth_wedges", counts(t.depth_wedges)},
                      {"depth_no_wedge", counts(t.depth_no_wedge)},
                      {"depth_target", counts(t.depth_target)},
                      {"by_bin", decile_counts(t.by_bin)}};
  if (!t.peak_force.empty()) {
    j["verdicts"] = counts(t.verdicts);
    j["peak_force"] = counts(t.peak_force);
    j["peak_force_over"] = t.peak_force_over;
    j["forces"] = t.forces;
    j["peak_force_min"] = t.peak_force_min;
    j["peak_force_max"] = t.peak_force_max;
    j["verdict_by_bin"] = decile_counts(t.verdict_by_bin);
  }
  return j;
}

namespace {

constexpr std::string_view kPartialFormat = "dualpeg-tolerance-partial";

// Reading a partial: every value checked where it is, "SOURCE: KEY: ...".
struct PartialReader {
  std::string source;  // the part file, echoed

  InputError error(std::string_view key, std::string_view what) const {
    return InputError(fmt::format("{}: {}: {}", source, key, what));
  }
  // obj[key] of an object that must hold exactly `keys`.
  void exactly(const nlohmann::json& obj, std::string_view key, const std::vector<std::string>& keys) const {
    if (!obj.is_object()) throw error(key, "must be an object");
    for (const auto& [k, v] : obj.items())
      if (std::find(keys.begin(), keys.end(), k) == keys.end())
        throw error(key, fmt::format("unknown key '{}'", echo(k)));
    for (const auto& k : keys)
      if (!obj.contains(k)) throw error(key, fmt::format("missing key '{}'", k));
  }
  std::uint64_t count(const nlohmann::json& v, std::string_view key, std::uint64_t lo, std::uint64_t hi) const {
    // nlohmann reads a non-negative integer as unsigned, -1 as signed, 1e300 as a float.
    if (!v.is_number_unsigned() || v.get<std::uint64_t>() < lo || v.get<std::uint64_t>() > hi)
      throw whole_range_error(fmt::format("{}: {}", source, key), lo, hi, echo(v.dump()));
    return v.get<std::uint64_t>();
  }
  double number(const nlohmann::json& v, std::string_view key) const {
    if (!v.is_number()) throw error(key, fmt::format("must be a number (got {})", echo(v.dump())));
    return v.get<double>();
  }
  std::string text(const nlohmann::json& v, std::string_view key) const {
    if (!v.is_string()) throw error(key, "must be a string");
    return v.get<std::string>();
  }
  // Counts into a fixed-size array or vector; each at most `hi` (Tally::check
  // then checks their sums).
  template <class A>
  void counts(const nlohmann::json& v, std::string_view key, A& out, std::uint64_t hi) const {
    if (!v.is_array() || v.size() != out.size())
      throw error(key, fmt::format("must be an array of {} counts", out.size()));
    for (std::size_t k = 0; k < out.size(); ++k) out[k] = count(v[k], fmt::format("{}[{}]", key, k), 0, hi);
  }
  template <class A>
  void deciles(const nlohmann::json& v, std::string_view key, A& out, std::uint64_t hi) const {
    if (!v.is_array() || v.size() != out.size())
      throw error(key, fmt::format("must be an array of {} inputs", out.size()));
    for (std::size_t i = 0; i < out.size(); ++i) {
      const std::string at = fmt::format("{}[{}]", key, i);
      if (!v[i].is_array() || v[i].size() != out[i].size())
        throw error(at, fmt::format("must be an array of {} deciles", out[i].size()));
      for (std::size_t b = 0; b < out[i].size(); ++b) counts(v[i][b], fmt::format("{}[{}]", at, b), out[i][b], hi);
    }
  }

  Tally tally(const nlohmann::json& j, const Study& st) const {
    std::vector<std::string> keys = {"samples", "outcomes", "no_entry", "two_points", "two_point_min",
                                     "two_point_max", "depth_wedges", "depth_no_wedge", "depth_target",
                                     "by_bin"};
    if (st.compliance)
      keys.insert(keys.end(), {"verdicts", "peak_force", "peak_force_over", "forces", "peak_force_min",
                               "peak_force_max", "verdict_by_bin"});
    exactly(j, "tally", keys);
    Tally t = Tally::of(st);
    t.samples = count(j["samples"], "tally.samples", 0, kMaxSamples);
    const std::uint64_t n = t.samples;  // no count exceeds the samples
    counts(j["outcomes"], "tally.outcomes", t.outcomes, n);
    counts(j["no_entry"], "tally.no_entry", t.no_entry, n);
    t.two_points = count(j["two_points"], "tally.two_points", 0, n);
    t.two_point_min = number(j["two_point_min"], "tally.two_point_min");
    t.two_point_max = number(j["two_point_max"], "tally.two_point_max");
    counts(j["depth_wedges"], "tally.depth_wedges", t.depth_wedges, n);
    counts(j["depth_no_wedge"], "tally.depth_no_wedge", t.depth_no_wedge, n);
    counts(j["depth_target"], "tally.depth_target", t.depth_target, n);
    deciles(j["by_bin"], "tally.by_bin", t.by_bin, n);
    if (st.compliance) {
      counts(j["verdicts"], "tally.verdicts", t.verdicts, n);
      counts(j["peak_force"], "tally.peak_force", t.peak_force, n);
      t.peak_force_over = count(j["peak_force_over"], "tally.peak_force_over", 0, n);
      t.forces = count(j["forces"], "tally.forces", 0, n);
      t.peak_force_min = number(j["peak_force_min"], "tally.peak_force_min");
      t.peak_force_max = number(j["peak_force_max"], "tally.peak_force_max");
      deciles(j["verdict_by_bin"], "tally.verdict_by_bin", t.verdict_by_bin, n);
    }
    try {
      t.check(st);
    } catch (const InputError& e) {
      throw InputError(fmt::format("{}: {}", source, e.what()));
    }
    return t;
  }
};

}  // namespace

nlohmann::json partial_json(const Partial& p) {
  return {{"format", kPartialFormat},
          {"version", 1},
          {"study_source", p.study_source},
          {"study_toml", p.study_toml},
          {"samples", p.samples},
          {"seed", p.seed},
          {"shard_count", p.shard_count},
          {"shards", p.shards},
          {"tally", tally_json(p.tally)}};
}

Partial partial_from_json(const nlohmann::json& j, const std::string& source) {
  const PartialReader read{echo(source, 200)};
  if (!j.is_object() || !j.contains("format") || j["format"] != kPartialFormat)
    throw InputError(fmt::format("{}: not a dualpeg tolerance partial (format {} version 1)", read.source,
                                 kPartialFormat));
  read.exactly(j, "partial",
               {"format", "version", "study_source", "study_toml", "samples", "seed", "shard_count", "shards",
                "tally"});
  if (j["version"] != 1) throw read.error("version", fmt::format("must be 1 (got {})", echo(j["version"].dump())));
  Partial p;
  p.study_source = read.text(j["study_source"], "study_source");
  p.study_toml = read.text(j["study_toml"], "study_toml");
  p.study = parse_study_toml(p.study_toml, read.source + ": study_toml");
  p.samples = read.count(j["samples"], "samples", 1, kMaxSamples);
  p.seed = read.count(j["seed"], "seed", 0, std::numeric_limits<std::uint64_t>::max());
  p.shard_count = read.count(j["shard_count"], "shard_count", 1, kMaxShards);
  const nlohmann::json& shards = j["shards"];
  if (!shards.is_array() || shards.empty()) throw read.error("shards", "must be a non-empty array of shard numbers");
  std::uint64_t held = 0;  // the samples of those shards
  std::set<std::uint64_t> listed;
  for (std::size_t k = 0; k < shards.size(); ++k) {
    const std::uint64_t i = read.count(shards[k], fmt::format("shards[{}]", k), 0, p.shard_count - 1);
    if (!listed.insert(i).second) throw read.error("shards", fmt::format("shard {} is listed twice", i));
    p.shards.push_back(i);
    const IndexRange r = shard_range(p.samples, i, p.shard_count);
    held += r.end - r.first;
  }
  p.tally = read.tally(j["tally"], p.study);
  if (p.tally.samples != held)
    throw read.error("tally.samples", fmt::format("{}, but its shards of {} samples in {} hold {}", p.tally.samples,
                                                  p.samples, p.shard_count, held));
  return p;
}

nlohmann::json report_json(const Study& st, std::uint64_t samples, std::uint64_t seed,
                           const Tally& t, const Summary& s) {
  const auto rate_json = [](const auto& r) {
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
  // {name: value} over the outcomes (and the verdicts with a compliance).
  const auto by_outcome = [](const auto& of) {
    nlohmann::json j = nlohmann::json::object();
    for (Outcome o : kAllOutcomes) j[std::string(outcome_name(o))] = of[static_cast<std::size_t>(index(o))];
    return j;
  };
  const auto by_verdict = [](const auto& of) {
    nlohmann::json j = nlohmann::json::object();
    for (InsertionVerdict v : kAllInsertionVerdicts)
      j[std::string(verdict_name(v))] = of[static_cast<std::size_t>(index(v))];
    return j;
  };
  nlohmann::json sensitivity = nlohmann::json::array();
  for (const auto& in : s.sensitivity) {
    nlohmann::json bins = nlohmann::json::array();
    for (const auto& b : in.bins) {
      nlohmann::json bin = {{"lo", number(b.lo)}, {"hi", number(b.hi)}, {"samples", b.samples},
                            {"outcomes", by_outcome(b.outcomes)}};
      if (st.compliance) bin["insertion"] = by_verdict(b.verdicts);
      bins.push_back(std::move(bin));
    }
    nlohmann::json entry = {{"input", input_key(in.input)},
                            {"failure_index", in.failure},
                            {"index", by_outcome(in.by_outcome)},
                            {"deciles", bins}};
    if (st.compliance) {
      entry["insertion_failure_index"] = in.insertion_failure;
      entry["insertion_index"] = by_verdict(in.by_verdict);
    }
    sensitivity.push_back(std::move(entry));
  }
  nlohmann::json report = {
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
        {"ranked_by", st.compliance ? "insertion_failure_index" : "failure_index"},
        {"ranking", sensitivity}}}};
  if (st.compliance) {
    nlohmann::json verdicts = nlohmann::json::object();
    for (const auto& r : s.verdicts) verdicts[std::string(verdict_name(r.verdict))] = rate_json(r);
    const StudyCompliance& c = *st.compliance;
    report["insertion"] = {
        {"outcomes", verdicts},
        {"failure", rate_json(s.insertion_failure)},
        {"failure_means", "does-not-enter or jammed or wedged (solver-failed counted apart)"},
        {"peak_force",
         {{"samples", t.forces},
          {"min", t.forces ? number(t.peak_force_min) : nlohmann::json(nullptr)},
          {"max", t.forces ? number(t.peak_force_max) : nlohmann::json(nullptr)},
          {"range", {0.0, c.force_max}},
          {"bins", counts(t.peak_force)},
          {"above_range", t.peak_force_over}}}};
  }
  return report;
}

std::string report_text(const Study& st, std::uint64_t samples, std::uint64_t seed,
                        const Tally& t, const Summary& s) {
  std::string out = fmt::format("tolerance study{}: {} samples, seed {}\n",
                                st.name.empty() ? "" : " '" + echo(st.name, st.name.size()) + "'", samples, seed);
  out += fmt::format("{:<23} {:>10}  {:>12}   {}\n", "outcome", "count", "probability", "95% Wilson interval");
  const auto row = [&](std::string_view name, const OutcomeRate& r) {
    out += fmt::format("{:<23} {:>10}  {:>12.6g}   [{:.6g}, {:.6g}]\n", name, r.count,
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
  if (st.compliance) {
    out += fmt::format("insertion through the compliance (kx {}, ktheta {}, lc {}, chamfer {}):\n",
                       st.compliance->kx, st.compliance->ktheta, st.compliance->lc,
                       st.compliance->chamfer_width);
    const auto vrow = [&](std::string_view name, const VerdictRate& r) {
      out += fmt::format("  {:<27} {:>10}  {:>12.6g}   [{:.6g}, {:.6g}]\n", name, r.count,
                         r.probability, r.wilson95.lo, r.wilson95.hi);
    };
    for (const auto& r : s.verdicts) vrow(verdict_name(r.verdict), r);
    vrow("failure (dne+jammed+wedged)", s.insertion_failure);
    if (t.forces)
      out += fmt::format("  peak insertion force: {} samples, {:.6g} .. {:.6g} ({} above the "
                         "histogram's {:g})\n",
                         t.forces, t.peak_force_min, t.peak_force_max, t.peak_force_over,
                         st.compliance->force_max);
  }
  if (!s.sensitivity.empty()) {
    out += st.compliance
               ? "sensitivity of insertion failure | of geometric failure (first-order index on "
                 "deciles, largest first):\n"
               : "sensitivity of failure (first-order index on deciles, largest first):\n";
    for (const auto& in : s.sensitivity)
      out += st.compliance ? fmt::format("  {:<8} {:>8.4f} | {:>8.4f}   ({})\n", input_key(in.input),
                                         in.insertion_failure, in.failure, input_title(in.input))
                           : fmt::format("  {:<8} {:>8.4f}   ({})\n", input_key(in.input),
                                         in.failure, input_title(in.input));
  }
  return out;
}

}  // namespace dualpeg::io
