#include "dualpeg/verify/derivation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <toml++/toml.h>

#include "dualpeg/errors.hpp"
#include "dualpeg/parts.hpp"
#include "dualpeg/row.hpp"
#include "dualpeg/verify/paper.hpp"

namespace dualpeg::verify {

namespace {

// One table per closed set of names: the enum value and its name in the files.
template <class E>
using Name = std::pair<E, std::string_view>;

constexpr Name<Kind> kKinds[] = {
    {Kind::Row, "row"},       {Kind::Arms, "arms"},   {Kind::Consequence, "consequence"},
    {Kind::Definition, "definition"}, {Kind::Claim, "claim"}, {Kind::Convention, "convention"},
    {Kind::Approximation, "approximation"}};
constexpr Name<Balance> kBalances[] = {
    {Balance::X, "x"}, {Balance::Z, "z"}, {Balance::Moment, "moment"}};
constexpr Name<Meaning> kMeanings[] = {
    {Meaning::Coefficient, "coefficient"}, {Meaning::Value, "value"},
    {Meaning::Intercept, "intercept"},     {Meaning::Slope, "slope"},
    {Meaning::XCrossing, "x-crossing"},    {Meaning::Abbreviation, "abbreviation"},
    {Meaning::Tie, "tie"},                 {Meaning::Name, "name"},
    {Meaning::Gap, "gap"}};
constexpr Name<ClaimKind> kClaims[] = {
    {ClaimKind::SlopeDepends, "slope-depends"}, {ClaimKind::ConstantSlope, "constant-slope"},
    {ClaimKind::Shrinks, "shrinks"},            {ClaimKind::Cone, "cone"},
    {ClaimKind::Apex, "apex"},                  {ClaimKind::Homogeneous, "homogeneous"},
    {ClaimKind::Least, "least"},                {ClaimKind::Wedging, "wedging"}};

template <class E, std::size_t N>
std::string_view name_in(const Name<E> (&names)[N], E e) {
  for (const auto& [v, n] : names)
    if (v == e) return n;
  return "?";
}
template <class E, std::size_t N>
std::optional<E> value_in(const Name<E> (&names)[N], std::string_view name) {
  for (const auto& [v, n] : names)
    if (n == name) return v;
  return std::nullopt;
}
// "a, b or c": the names, for a message.
template <class E, std::size_t N>
std::string listed(const Name<E> (&names)[N]) {
  std::string out;
  for (std::size_t i = 0; i < N; ++i)
    out += fmt::format("{}{}", i == 0 ? "" : i + 1 == N ? " or " : ", ", names[i].second);
  return out;
}

// Step::Body's alternatives are in the order of Kind.
template <Kind K, class T>
constexpr bool kind_is = std::is_same_v<std::variant_alternative_t<static_cast<std::size_t>(K),
                                                                   Step::Body>,
                                        T>;
static_assert(kind_is<Kind::Row, Step::Row> && kind_is<Kind::Arms, Step::Arms> &&
              kind_is<Kind::Consequence, Step::Consequence> &&
              kind_is<Kind::Definition, Step::Definition> && kind_is<Kind::Claim, Step::Claim> &&
              kind_is<Kind::Convention, Step::Convention> &&
              kind_is<Kind::Approximation, Step::Approximation>);

}  // namespace

std::string_view kind_name(Kind k) { return name_in(kKinds, k); }
std::string_view balance_name(Balance b) { return name_in(kBalances, b); }
std::string_view meaning_name(Meaning m) { return name_in(kMeanings, m); }
std::string convention_name(int moment_sign) { return moment_sign > 0 ? "ccw" : "cw"; }

namespace {

std::string at(const std::string& path, const toml::node& n) {
  return fmt::format("{}:{}", path, n.source().begin.line);
}

class StepReader {
 public:
  StepReader(const std::string& path, const toml::table& t) : path_(path), t_(t) {}

  std::string where() const { return at(path_, t_); }
  std::string where(std::string_view key) const {
    if (const toml::node* n = t_.get(key)) return at(path_, *n);
    return where();
  }
  [[noreturn]] void fail(std::string_view key, const std::string& msg) const {
    throw InputError(fmt::format("{}: {}{}", where(key), id_.empty() ? "" : "step '" + id_ + "': ",
                                 msg));
  }
  void set_id(std::string id) { id_ = std::move(id); }

  bool has(std::string_view key) const { return t_.contains(key); }
  std::string str(std::string_view key, bool required) {
    used_.insert(std::string(key));
    const toml::node* n = t_.get(key);
    if (!n) {
      if (required) fail(key, fmt::format("expected key '{}' (a string)", key));
      return {};
    }
    if (!n->is_string()) fail(key, fmt::format("expected '{}' to be a string", key));
    return n->as_string()->get();
  }
  bool boolean(std::string_view key) {
    used_.insert(std::string(key));
    const toml::node* n = t_.get(key);
    if (!n) return false;
    if (!n->is_boolean()) fail(key, fmt::format("expected '{}' to be true or false", key));
    return n->as_boolean()->get();
  }
  int integer(std::string_view key, int def) {
    used_.insert(std::string(key));
    const toml::node* n = t_.get(key);
    if (!n) return def;
    if (!n->is_integer()) fail(key, fmt::format("expected '{}' to be an integer", key));
    return static_cast<int>(n->as_integer()->get());
  }
  std::vector<std::string> strings(std::string_view key, bool required) {
    used_.insert(std::string(key));
    std::vector<std::string> out;
    const toml::node* n = t_.get(key);
    if (!n) {
      if (required) fail(key, fmt::format("expected key '{}' (an array of strings)", key));
      return out;
    }
    const toml::array* a = n->as_array();
    if (!a) fail(key, fmt::format("expected '{}' to be an array of strings", key));
    for (const auto& e : *a) {
      if (!e.is_string()) fail(key, fmt::format("expected '{}' to hold only strings", key));
      out.push_back(e.as_string()->get());
    }
    return out;
  }
  std::vector<std::vector<std::string>> string_pairs(std::string_view key) {
    used_.insert(std::string(key));
    std::vector<std::vector<std::string>> out;
    const toml::node* n = t_.get(key);
    const toml::array* a = n ? n->as_array() : nullptr;
    if (!a) fail(key, fmt::format("expected '{}' = [[\"X\", \"Y\"], ...]", key));
    for (const auto& e : *a) {
      const toml::array* p = e.as_array();
      if (!p || p->size() != 2 || !(*p)[0].is_string() || !(*p)[1].is_string())
        fail(key, fmt::format("expected each entry of '{}' to be a pair of strings", key));
      out.push_back({(*p)[0].as_string()->get(), (*p)[1].as_string()->get()});
    }
    return out;
  }
  void reject_unknown() const {
    for (const auto& [k, v] : t_)
      if (!used_.contains(std::string(k.str())))
        throw InputError(fmt::format("{}: step '{}': unknown key '{}' for a step of kind '{}'", at(path_, v),
                                     id_, k.str(), kind_));
  }
  void set_kind(std::string k) { kind_ = std::move(k); }

 private:
  std::string path_;
  const toml::table& t_;
  std::set<std::string> used_;
  std::string id_, kind_;
};

// ---- the fields of each kind ---------------------------------------------
// Each reads only its kind's keys; reject_unknown refuses the rest.

std::vector<GiNaC::symbol> symbol_list(StepReader& r, std::string_view key) {
  std::vector<GiNaC::symbol> out;
  for (const auto& name : r.strings(key, false)) {
    const GiNaC::ex e = parse_expr(name, r.where(key));
    if (!GiNaC::is_a<GiNaC::symbol>(e)) r.fail(key, fmt::format("'{}' is not a symbol", name));
    out.push_back(GiNaC::ex_to<GiNaC::symbol>(e));
  }
  return out;
}
Given read_given(StepReader& r) {
  Given g;
  if (!r.has("given")) return g;
  g.text = r.str("given", true);
  g.equations = parse_equations(g.text, r.where("given"));
  return g;
}
std::vector<GiNaC::ex> inequalities(StepReader& r, std::string_view key, bool required) {
  std::vector<GiNaC::ex> out;
  for (const auto& text : r.strings(key, required))
    out.push_back(parse_inequality(text, r.where(key)));
  return out;
}
// "NAME = form", one '=' (definitions, approximations).
bool names_one_symbol(const Step& s) {
  return s.printed.size() == 1 && s.printed[0].rhs.size() == 1 &&
         GiNaC::is_a<GiNaC::symbol>(s.printed[0].lhs);
}

Step::Row read_row(StepReader& r, const Step& s) {
  Step::Row row;
  const std::string balance = r.str("row", true);
  const auto b = value_in(kBalances, balance);
  if (!b) r.fail("row", fmt::format("row must be \"x\", \"z\" or \"moment\"; got '{}'", balance));
  row.balance = *b;
  if (s.printed.size() != 1 || s.printed[0].rhs.size() != 1)
    r.fail(s.unparsed ? "reading" : "printed",
           "a row is one equation 'expr = 0' (or 'lhs = rhs'), with one '='");
  if (row.balance == Balance::Moment) {
    row.convention = r.str("convention", true);
    row.arms = r.str("arms", false);
  }
  return row;
}

Step::Arms read_arms(StepReader& r, const Step& s) {
  Step::Arms arms{r.str("row_step", true)};
  for (const auto& eq : s.printed)
    if (!GiNaC::is_a<GiNaC::symbol>(eq.lhs))
      r.fail("printed", "arms are written 'r_a = ..., r_b = r_d = ...'");
  return arms;
}

Step::Consequence read_consequence(StepReader& r, const Step& s) {
  Step::Consequence c;
  if (s.rests_on.empty()) r.fail("rests_on", "a consequence needs rests_on = [ids]");
  c.solve_for = symbol_list(r, "solve_for");
  c.closed_form = r.boolean("closed_form");
  c.given = read_given(r);
  return c;
}

Step::Approximation read_approximation(StepReader& r, const Step& s) {
  Step::Approximation a;
  if (s.rests_on.size() != 1)
    r.fail("rests_on", "an approximation rests on one step: the exact definition of its name");
  if (!names_one_symbol(s)) r.fail("printed", "an approximation is written 'NAME = form'");
  const GiNaC::ex v = parse_expr(r.str("variable", true), r.where("variable"));
  if (!GiNaC::is_a<GiNaC::symbol>(v)) r.fail("variable", "expected the name of one symbol");
  a.variable = GiNaC::ex_to<GiNaC::symbol>(v);
  a.order = r.integer("order", 1);
  if (a.order < 0 || a.order > 4) r.fail("order", "order must be 0 to 4");
  return a;
}

Step::Definition read_definition(StepReader& r, const Step& s) {
  Step::Definition d;
  const std::string meaning = r.str("meaning", true);
  const auto m = value_in(kMeanings, meaning);
  if (!m)
    r.fail("meaning", fmt::format("unknown meaning '{}'; expected {}", meaning, listed(kMeanings)));
  d.meaning = *m;
  if (!names_one_symbol(s)) r.fail("printed", "a definition is written 'NAME = expression'");
  d.sign = r.integer("sign", 1);
  if (d.sign != 1 && d.sign != -1) r.fail("sign", "sign must be 1 or -1");
  if (d.meaning == Meaning::Coefficient) {
    d.of = parse_expr(r.str("of", true), r.where("of"));
    d.other = parse_expr(r.str("other", true), r.where("other"));
  }
  if (r.has("tilt")) {
    const std::string tilt = r.str("tilt", true);
    if (tilt != "+" && tilt != "-") r.fail("tilt", "tilt must be \"+\" or \"-\"");
    d.minus_tilt = tilt == "-";
  }
  if (d.meaning == Meaning::Value) d.at = parse_expr(r.str("at", true), r.where("at"));
  if (d.meaning == Meaning::Gap) {
    d.site = r.str("site", true);
    try {
      // A row's site (row.hpp) by its form; the row's size is the manifest's (judge/gap.cpp).
      if (d.site.starts_with("peg")) (void)parse_row_site(d.site, kMaxPegs);
      else (void)parse_site(d.site);
    } catch (const InputError& e) {
      r.fail("site", e.what());
    }
  }
  const bool stands_alone = d.meaning == Meaning::Abbreviation || d.meaning == Meaning::Tie ||
                            d.meaning == Meaning::Name || d.meaning == Meaning::Gap;
  if (!stands_alone && s.rests_on.empty())
    r.fail("rests_on", "a definition of a line's quantity needs rests_on = [the line]");
  return d;
}

Step::Claim read_claim(StepReader& r) {
  Step::Claim c;
  const std::string claim = r.str("claim", true);
  const auto k = value_in(kClaims, claim);
  if (!k) r.fail("claim", fmt::format("unknown claim '{}'; expected {}", claim, listed(kClaims)));
  c.claim = *k;
  switch (c.claim) {
    case ClaimKind::Least:
    case ClaimKind::Wedging:
      if (c.claim == ClaimKind::Least) {
        c.states = r.strings("states", true);
        if (c.states.size() < 2) r.fail("states", "expected at least two states to compare");
      } else {
        c.sections = {r.str("section", true)};
      }
      c.condition = inequalities(r, "condition", true);
      c.domain = inequalities(r, "domain", false);
      c.given = read_given(r);
      for (const auto& eq : c.given.equations)
        if (!GiNaC::is_a<GiNaC::symbol>(eq.lhs) || eq.rhs.size() != 1)
          r.fail("given", "a claim's special case is written 'NAME = value, ...'");
      break;
    case ClaimKind::Apex:
      c.sections = {r.str("section", true)};
      c.fans = r.strings("fans", true);
      for (const auto& fan : c.fans)
        if (!GiNaC::is_a<GiNaC::symbol>(parse_expr(fan, r.where("fans"))))
          r.fail("fans", fmt::format("'{}' is not the name of a parameter", fan));
      for (const auto& p : r.string_pairs("points")) {
        c.points.emplace_back(parse_expr(p[0], r.where("points")),
                              parse_expr(p[1], r.where("points")));
        c.point_text.push_back(fmt::format("({}, {})", p[0], p[1]));
      }
      break;
    case ClaimKind::ConstantSlope:
    case ClaimKind::Homogeneous:
      c.sections = r.strings("sections", true);
      break;
    case ClaimKind::SlopeDepends:
    case ClaimKind::Shrinks:
    case ClaimKind::Cone:
      c.on = r.strings("on", true);
      for (const auto& o : c.on) {
        const auto colon = o.rfind(':');
        if (colon == std::string::npos || colon == 0 || colon + 1 == o.size())
          r.fail("on", fmt::format("expected entries 'SECTION:NAME' (a section and the "
                                   "parameter, e.g. '2.4:k'); got '{}'", o));
        const GiNaC::ex p = parse_expr(o.substr(colon + 1), r.where("on"));
        if (!GiNaC::is_a<GiNaC::symbol>(p))
          r.fail("on", fmt::format("'{}' does not name a parameter after ':'", o));
      }
      break;
  }
  return c;
}

Step::Convention read_convention(StepReader& r) {
  const std::string m = r.str("moment", true);
  if (m != "ccw" && m != "cw")
    r.fail("moment", fmt::format("moment must be \"ccw\" or \"cw\"; got '{}'", m));
  return {m == "ccw" ? 1 : -1};
}

// ---- one step ---------------------------------------------------------------

Step read_step(const std::string& path, const toml::table& t, const std::string& section) {
  StepReader r(path, t);
  Step s;
  s.section = section;
  s.where = r.where();
  s.id = r.str("id", true);
  r.set_id(s.id);
  const std::string kind_text = r.str("kind", true);
  r.set_kind(kind_text);
  const auto found = value_in(kKinds, kind_text);
  if (!found)
    r.fail("kind", fmt::format("unknown kind '{}'; expected {}", kind_text, listed(kKinds)));
  const Kind kind = *found;
  s.latex = r.str("latex", kind != Kind::Claim);
  s.remark = r.str("remark", false);
  s.text = r.str("text", false);
  s.unparsed = r.boolean("unparsed");
  s.rests_on = r.strings("rests_on", false);

  const bool needs_expr = kind != Kind::Claim && kind != Kind::Convention;
  if (needs_expr) {
    if (s.unparsed) {
      if (r.has("printed"))
        r.fail("printed", "an unparsed step keeps only its LaTeX; give the checked 'reading'");
      s.printed_text = r.str("reading", true);
      s.other_readings = r.strings("other_readings", false);
      for (const auto& o : s.other_readings)
        s.others.push_back(parse_equations(o, r.where("other_readings")));
    } else {
      s.printed_text = r.str("printed", true);
    }
    s.printed = parse_equations(s.printed_text, r.where(s.unparsed ? "reading" : "printed"));
  }

  switch (kind) {
    case Kind::Row: s.body = read_row(r, s); break;
    case Kind::Arms: s.body = read_arms(r, s); break;
    case Kind::Consequence: s.body = read_consequence(r, s); break;
    case Kind::Definition: s.body = read_definition(r, s); break;
    case Kind::Claim: s.body = read_claim(r); break;
    case Kind::Convention: s.body = read_convention(r); break;
    case Kind::Approximation: s.body = read_approximation(r, s); break;
  }
  r.reject_unknown();
  return s;
}

}  // namespace

SectionFile parse_section_toml(const std::string& text, const std::string& path) {
  toml::table root;
  try {
    root = toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    throw InputError(fmt::format("{}:{}: {}", path, e.source().begin.line, e.description()));
  }
  SectionFile f;
  f.path = path;
  const auto top_str = [&](std::string_view key) {
    const toml::node* n = root.get(key);
    if (!n || !n->is_string())
      throw InputError(fmt::format("{}:{}: expected top-level key '{}' (a string)", path,
                                   n ? n->source().begin.line : 1, key));
    return n->as_string()->get();
  };
  for (const auto& [k, v] : root)
    if (k.str() != "section" && k.str() != "title" && k.str() != "pegs" && k.str() != "step")
      throw InputError(fmt::format("{}:{}: unknown top-level key '{}' (expected section, title, "
                                   "pegs, [[step]])",
                                   path, v.source().begin.line, k.str()));
  f.section = top_str("section");
  f.title = top_str("title");
  const std::string pegs = top_str("pegs");
  if (pegs != "equal" && pegs != "unequal")
    throw InputError(fmt::format("{}:{}: pegs must be \"equal\" or \"unequal\"", path,
                                 root.get("pegs")->source().begin.line));
  f.pegs = pegs == "equal" ? Pegs::Equal : Pegs::Unequal;
  const toml::node* steps = root.get("step");
  if (!steps || !steps->is_array_of_tables())
    throw InputError(fmt::format("{}:1: expected [[step]] tables", path));
  for (const auto& n : *steps->as_array()) f.steps.push_back(read_step(path, *n.as_table(), f.section));
  return f;
}

std::vector<SectionFile> link_derivations(std::vector<SectionFile> files) {
  std::sort(files.begin(), files.end(),
            [](const SectionFile& a, const SectionFile& b) { return a.section < b.section; });
  std::set<std::string> sections;
  for (const auto& f : files)
    if (!sections.insert(f.section).second)
      throw InputError(fmt::format("{}:1: section {} is given by two files", f.path, f.section));
  std::map<std::string, const Step*> seen;
  const auto need = [&](const Step& s, const std::string& ref, std::string_view key,
                        std::optional<Kind> kind) {
    const auto it = seen.find(ref);
    if (it == seen.end())
      throw InputError(fmt::format("{}: step '{}': {} '{}' is not an earlier step", s.where, s.id,
                                   key, ref));
    if (kind && it->second->kind() != *kind)
      throw InputError(fmt::format("{}: step '{}': {} '{}' must be a step of kind '{}'", s.where, s.id, key,
                                   ref, kind_name(*kind)));
  };
  for (const auto& f : files)
    for (const auto& s : f.steps) {
      for (const auto& ref : s.rests_on) need(s, ref, "rests_on", std::nullopt);
      if (const auto* c = std::get_if<Step::Claim>(&s.body))
        for (const auto& ref : c->states) need(s, ref, "states", Kind::Consequence);
      if (const auto* row = std::get_if<Step::Row>(&s.body);
          row && row->balance == Balance::Moment && row->convention != "ccw")
        need(s, row->convention, "convention", Kind::Convention);
      if (const auto* arms = std::get_if<Step::Arms>(&s.body))
        need(s, arms->row_step, "row_step", Kind::Row);
      if (!seen.emplace(s.id, &s).second)
        throw InputError(fmt::format("{}: step id '{}' is used twice", s.where, s.id));
    }
  // A moment row's arms step comes after it (the paper prints the arms below the row).
  for (const auto& f : files)
    for (const auto& s : f.steps)
      if (const auto* row = std::get_if<Step::Row>(&s.body); row && !row->arms.empty()) {
        const auto it = seen.find(row->arms);
        if (it == seen.end() || it->second->kind() != Kind::Arms)
          throw InputError(fmt::format("{}: step '{}': arms '{}' is not an arms step", s.where,
                                       s.id, row->arms));
      }
  return files;
}

GiNaC::ex parse_inequality(const std::string& text, const std::string& where) {
  const auto at = text.find_first_of("<>");
  if (at == std::string::npos || text.find_first_of("<>=", at + 1) != std::string::npos ||
      text.find('=') != std::string::npos)
    throw InputError(fmt::format("{}: expected a strict inequality 'a > b' or 'a < b'; got '{}'",
                                 where, text.substr(0, 60)));
  const GiNaC::ex a = parse_expr(text.substr(0, at), where),
                  b = parse_expr(text.substr(at + 1), where);
  return text[at] == '>' ? a - b : b - a;
}

std::vector<SectionFile> load_derivations(const std::string& dir) {
  return load_derivation_folder(dir).files;
}

}  // namespace dualpeg::verify
