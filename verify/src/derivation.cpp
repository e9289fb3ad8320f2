#include "dualpeg/verify/derivation.hpp"
#include "text_file.hpp"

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
#include "dualpeg/verify/paper.hpp"

namespace dualpeg::verify {

std::string_view kind_name(Kind k) {
  switch (k) {
    case Kind::Row: return "row";
    case Kind::Arms: return "arms";
    case Kind::Consequence: return "consequence";
    case Kind::Definition: return "definition";
    case Kind::Claim: return "claim";
    case Kind::Convention: return "convention";
    case Kind::Approximation: return "approximation";
  }
  return "?";
}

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
        throw InputError(fmt::format("{}: step '{}': unknown key '{}' for a {} step", at(path_, v),
                                     id_, k.str(), kind_));
  }
  void set_kind(std::string k) { kind_ = std::move(k); }

 private:
  std::string path_;
  const toml::table& t_;
  std::set<std::string> used_;
  std::string id_, kind_;
};

Step read_step(const std::string& path, const toml::table& t, const std::string& section) {
  StepReader r(path, t);
  Step s;
  s.section = section;
  s.where = r.where();
  s.id = r.str("id", true);
  r.set_id(s.id);
  s.kind_text = r.str("kind", true);
  r.set_kind(s.kind_text);
  static const std::map<std::string, Kind> kinds = {
      {"row", Kind::Row},         {"arms", Kind::Arms},   {"consequence", Kind::Consequence},
      {"definition", Kind::Definition}, {"claim", Kind::Claim}, {"convention", Kind::Convention},
      {"approximation", Kind::Approximation}};
  const auto k = kinds.find(s.kind_text);
  if (k == kinds.end())
    r.fail("kind", fmt::format("unknown kind '{}'; expected row, arms, consequence, definition, "
                               "claim, convention or approximation",
                               s.kind_text));
  s.kind = k->second;
  s.latex = r.str("latex", s.kind != Kind::Claim);
  s.remark = r.str("remark", false);
  s.text = r.str("text", false);
  s.unparsed = r.boolean("unparsed");
  s.rests_on = r.strings("rests_on", false);

  const bool needs_expr = s.kind != Kind::Claim && s.kind != Kind::Convention;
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
  const auto symbol_list = [&](std::string_view key) {
    std::vector<GiNaC::symbol> out;
    for (const auto& name : r.strings(key, false)) {
      const GiNaC::ex e = parse_expr(name, r.where(key));
      if (!GiNaC::is_a<GiNaC::symbol>(e)) r.fail(key, fmt::format("'{}' is not a symbol", name));
      out.push_back(GiNaC::ex_to<GiNaC::symbol>(e));
    }
    return out;
  };
  const auto given = [&] {
    if (!r.has("given")) return;
    s.given_text = r.str("given", true);
    s.given = parse_equations(s.given_text, r.where("given"));
  };
  const auto inequalities = [&](std::string_view key, bool required) {
    std::vector<GiNaC::ex> out;
    for (const auto& text : r.strings(key, required))
      out.push_back(parse_inequality(text, r.where(key)));
    return out;
  };

  switch (s.kind) {
    case Kind::Row:
      s.row = r.str("row", true);
      if (s.row != "x" && s.row != "z" && s.row != "moment")
        r.fail("row", fmt::format("row must be \"x\", \"z\" or \"moment\"; got '{}'", s.row));
      if (s.printed.size() != 1 || s.printed[0].rhs.size() != 1)
        r.fail(s.unparsed ? "reading" : "printed",
               "a row is one equation 'expr = 0' (or 'lhs = rhs'), with one '='");
      if (s.row == "moment") {
        s.convention = r.str("convention", true);
        s.arms = r.str("arms", false);
      }
      break;
    case Kind::Arms:
      s.row_step = r.str("row_step", true);
      for (const auto& eq : s.printed)
        if (!GiNaC::is_a<GiNaC::symbol>(eq.lhs))
          r.fail("printed", "arms are written 'r_a = ..., r_b = r_d = ...'");
      break;
    case Kind::Consequence:
      if (s.rests_on.empty()) r.fail("rests_on", "a consequence needs rests_on = [ids]");
      s.solve_for = symbol_list("solve_for");
      s.closed_form = r.boolean("closed_form");
      given();
      break;
    case Kind::Approximation: {
      if (s.rests_on.size() != 1)
        r.fail("rests_on", "an approximation rests on one step: the exact definition of its name");
      if (s.printed.size() != 1 || s.printed[0].rhs.size() != 1 ||
          !GiNaC::is_a<GiNaC::symbol>(s.printed[0].lhs))
        r.fail("printed", "an approximation is written 'NAME = form'");
      const GiNaC::ex v = parse_expr(r.str("variable", true), r.where("variable"));
      if (!GiNaC::is_a<GiNaC::symbol>(v)) r.fail("variable", "expected the name of one symbol");
      s.variable = GiNaC::ex_to<GiNaC::symbol>(v);
      s.order = r.integer("order", 1);
      if (s.order < 0 || s.order > 4) r.fail("order", "order must be 0 to 4");
      break;
    }
    case Kind::Definition: {
      s.meaning = r.str("meaning", true);
      static const std::set<std::string> meanings = {"coefficient",  "value", "intercept",
                                                     "slope",        "x-crossing",
                                                     "abbreviation", "tie", "name", "gap"};
      if (!meanings.contains(s.meaning))
        r.fail("meaning", fmt::format("unknown meaning '{}'; expected coefficient, value, "
                                      "intercept, slope, x-crossing, abbreviation, tie, name "
                                      "or gap",
                                      s.meaning));
      if (s.printed.size() != 1 || s.printed[0].rhs.size() != 1 ||
          !GiNaC::is_a<GiNaC::symbol>(s.printed[0].lhs))
        r.fail("printed", "a definition is written 'NAME = expression'");
      s.sign = r.integer("sign", 1);
      if (s.sign != 1 && s.sign != -1) r.fail("sign", "sign must be 1 or -1");
      if (s.meaning == "coefficient") {
        s.of = parse_expr(r.str("of", true), r.where("of"));
        s.other = parse_expr(r.str("other", true), r.where("other"));
      }
      if (r.has("tilt")) {
        const std::string tilt = r.str("tilt", true);
        if (tilt != "+" && tilt != "-") r.fail("tilt", "tilt must be \"+\" or \"-\"");
        s.minus_tilt = tilt == "-";
      }
      if (s.meaning == "value") s.at = parse_expr(r.str("at", true), r.where("at"));
      if (s.meaning == "gap") {
        s.site = r.str("site", true);
        try {
          (void)parse_site(s.site);
        } catch (const InputError& e) {
          r.fail("site", e.what());
        }
      }
      const bool stands_alone = s.meaning == "abbreviation" || s.meaning == "tie" ||
                                s.meaning == "name" || s.meaning == "gap";
      if (!stands_alone && s.rests_on.empty())
        r.fail("rests_on", "a definition of a line's quantity needs rests_on = [the line]");
      break;
    }
    case Kind::Claim: {
      s.claim = r.str("claim", true);
      static const std::set<std::string> claims = {"slope-depends", "constant-slope", "shrinks",
                                                   "cone",          "apex",           "homogeneous",
                                                   "least",         "wedging"};
      if (!claims.contains(s.claim))
        r.fail("claim", fmt::format("unknown claim '{}'; expected slope-depends, constant-slope, "
                                    "shrinks, cone, apex, homogeneous, least or wedging",
                                    s.claim));
      if (s.claim == "least" || s.claim == "wedging") {
        if (s.claim == "least") {
          s.states = r.strings("states", true);
          if (s.states.size() < 2) r.fail("states", "expected at least two states to compare");
        } else {
          s.sections = {r.str("section", true)};
        }
        s.condition = inequalities("condition", true);
        s.domain = inequalities("domain", false);
        given();
        for (const auto& eq : s.given)
          if (!GiNaC::is_a<GiNaC::symbol>(eq.lhs) || eq.rhs.size() != 1)
            r.fail("given", "a claim's special case is written 'NAME = value, ...'");
      } else if (s.claim == "apex") {
        s.sections = {r.str("section", true)};
        s.fans = r.strings("fans", true);
        for (const auto& fan : s.fans)
          if (!GiNaC::is_a<GiNaC::symbol>(parse_expr(fan, r.where("fans"))))
            r.fail("fans", fmt::format("'{}' is not the name of a parameter", fan));
        for (const auto& p : r.string_pairs("points")) {
          s.points.emplace_back(parse_expr(p[0], r.where("points")),
                                parse_expr(p[1], r.where("points")));
          s.point_text.push_back(fmt::format("({}, {})", p[0], p[1]));
        }
      } else if (s.claim == "constant-slope" || s.claim == "homogeneous") {
        s.sections = r.strings("sections", true);
      } else {
        s.on = r.strings("on", true);
        for (const auto& o : s.on) {
          const auto colon = o.rfind(':');
          if (colon == std::string::npos || colon == 0 || colon + 1 == o.size())
            r.fail("on", fmt::format("expected entries 'SECTION:NAME' (a section and the "
                                     "parameter, e.g. '2.4:k'); got '{}'", o));
          const GiNaC::ex p = parse_expr(o.substr(colon + 1), r.where("on"));
          if (!GiNaC::is_a<GiNaC::symbol>(p))
            r.fail("on", fmt::format("'{}' does not name a parameter after ':'", o));
        }
      }
      break;
    }
    case Kind::Convention: {
      const std::string m = r.str("moment", true);
      if (m != "ccw" && m != "cw")
        r.fail("moment", fmt::format("moment must be \"ccw\" or \"cw\"; got '{}'", m));
      s.moment_sign = m == "ccw" ? 1 : -1;
      break;
    }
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

SectionFile read_section_file(const std::string& path) {
  return parse_section_toml(read_text_file(path, "derivation file"), path);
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
    if (kind && it->second->kind != *kind)
      throw InputError(fmt::format("{}: step '{}': {} '{}' must be a {} step", s.where, s.id, key,
                                   ref, kind_name(*kind)));
  };
  for (const auto& f : files)
    for (const auto& s : f.steps) {
      for (const auto& ref : s.rests_on) need(s, ref, "rests_on", std::nullopt);
      for (const auto& ref : s.states) need(s, ref, "states", Kind::Consequence);
      if (s.kind == Kind::Row && s.row == "moment" && s.convention != "ccw")
        need(s, s.convention, "convention", Kind::Convention);
      if (s.kind == Kind::Arms) need(s, s.row_step, "row_step", Kind::Row);
      if (!seen.emplace(s.id, &s).second)
        throw InputError(fmt::format("{}: step id '{}' is used twice", s.where, s.id));
    }
  // A moment row's arms step comes after it (the paper prints the arms below the row).
  for (const auto& f : files)
    for (const auto& s : f.steps)
      if (s.kind == Kind::Row && !s.arms.empty()) {
        const auto it = seen.find(s.arms);
        if (it == seen.end() || it->second->kind != Kind::Arms)
          throw InputError(fmt::format("{}: step '{}': arms '{}' is not an arms step", s.where,
                                       s.id, s.arms));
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
