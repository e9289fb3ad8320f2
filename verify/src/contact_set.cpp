#include "dualpeg/verify/contact_set.hpp"
#include "text_file.hpp"

#include <fmt/format.h>

#include <fstream>
#include <set>
#include <sstream>

#include "contact_toml.hpp"
#include "dualpeg/errors.hpp"

namespace dualpeg::verify {

using namespace GiNaC;

namespace detail {
namespace {

std::string at(const std::string& path, const toml::node& n) {
  return fmt::format("{}:{}", path, n.source().begin.line);
}

// The names a position or ratio may not use: the wrench, the diagram's axes
// and the normal forces (a position is geometry, fixed before any force acts).
bool is_load_or_force(const symbol& s, const std::set<std::string>& forces) {
  const auto& S = symbols();
  for (const symbol* t : {&S.Fx, &S.Fz, &S.M, &S.X, &S.Y})
    if (s.is_equal(*t)) return true;
  return forces.contains(s.get_name());
}

void refuse_loads(const ex& e, const std::string& key, const std::string& where,
                  const std::set<std::string>& forces) {
  for (const_preorder_iterator it = e.preorder_begin(); it != e.preorder_end(); ++it)
    if (is_a<symbol>(*it) && is_load_or_force(ex_to<symbol>(*it), forces))
      throw InputError(fmt::format("{}: contact '{}' uses {}: a position, normal or ratio is "
                                   "geometry and may not depend on the wrench (Fx, Fz, M), the "
                                   "axes X, Y or a normal force",
                                   where, key, ex_to<symbol>(*it).get_name()));
}

// A ratio of normal forces is ≥ 0 whatever the (positive) parameters are:
// refuse one that is not positive at some positive point. Points: every symbol
// at 1/2, 1, 3 (one at a time varied from 1), which catches −k, 1 − k, k − 2.
void require_positive_ratio(const ex& ratio, const std::string& text, const std::string& where) {
  lst syms;
  for (const_preorder_iterator it = ratio.preorder_begin(); it != ratio.preorder_end(); ++it)
    if (is_a<symbol>(*it) && !syms.has(*it)) syms.append(*it);
  const auto value = [&](std::size_t varied, const numeric& v) {
    exmap m;
    for (std::size_t i = 0; i < syms.nops(); ++i) m[syms.op(i)] = i == varied ? v : numeric(1);
    return ratio.subs(m);
  };
  std::vector<std::pair<std::size_t, numeric>> points = {{syms.nops(), 1}};
  for (std::size_t i = 0; i < syms.nops(); ++i)
    for (const numeric& v : {numeric(1, 2), numeric(3), numeric(1, 100), numeric(100)})
      points.emplace_back(i, v);
  for (const auto& [i, v] : points) {
    ex val;
    try {
      val = normal(value(i, v));
    } catch (const std::exception&) {
      continue;  // a pole at this point: not a sign
    }
    if (!is_a<numeric>(val) || !(ex_to<numeric>(val) > 0))
      throw InputError(fmt::format(
          "{}: ratio '{}' must be positive for every positive value of its parameters (a ratio "
          "of normal forces f ≥ 0); it is {}{}",
          where, text, to_text(val),
          i < syms.nops() ? fmt::format(" at {} = {} (the others 1)", to_text(syms.op(i)), to_text(v))
          : syms.nops() > 0 ? " with every parameter 1"
                            : ""));
  }
}

}  // namespace

void declare_symbols(const toml::node* symbols_node, const std::string& path) {
  if (!symbols_node) return;
  const toml::array* a = symbols_node->as_array();
  if (!a) throw InputError(at(path, *symbols_node) + ": expected symbols = [\"name\", ...]");
  for (const auto& e : *a) {
    if (!e.is_string())
      throw InputError(at(path, e) + ": expected each entry of 'symbols' to be a name");
    declare_symbol(e.as_string()->get(), "", at(path, e));
  }
}

std::vector<SymbolicContact> parse_contacts(const toml::node* node, const std::string& path,
                                            const std::string& where_owner) {
  const toml::array* arr = node ? node->as_array() : nullptr;
  if (!arr || arr->empty() || !arr->is_array_of_tables())
    throw InputError(where_owner + ": expected [[contact]] tables");
  if (arr->size() > kMaxContacts)
    throw InputError(fmt::format("{}: at most {} contacts", at(path, *node), kMaxContacts));
  std::vector<SymbolicContact> cs;
  std::vector<std::pair<std::string, std::string>> ties;  // base name, where
  std::set<std::string> names, forces;
  for (std::size_t i = 0; i < arr->size(); ++i) {
    forces.insert(fmt::format("f{}", i + 1));
    const toml::node& n = *arr->get(i);
    if (const auto* t = n.as_table())
      if (const auto nm = (*t)["name"].value<std::string>()) forces.insert(*nm);
  }
  for (const auto& node_c : *arr) {
    const toml::table& t = *node_c.as_table();
    const std::string where = at(path, node_c);
    for (const auto& [k, v] : t)
      if (k.str() != "name" && k.str() != "x" && k.str() != "z" && k.str() != "n" &&
          k.str() != "tied_to" && k.str() != "ratio")
        throw InputError(fmt::format("{}: unknown key '{}' (expected name, x, z, n, tied_to, "
                                     "ratio)",
                                     at(path, v), k.str()));
    const auto line_of = [&](const char* key) {
      const toml::node* v = t.get(key);
      return v ? at(path, *v) : where;
    };
    const auto str = [&](const char* key) {
      const auto v = t[key].value<std::string>();
      if (!v) throw InputError(fmt::format("{}: contact needs '{}' (a string)", line_of(key), key));
      return *v;
    };
    SymbolicContact c;
    c.name = str("name");
    if (!names.insert(c.name).second)
      throw InputError(fmt::format("{}: two contacts are named '{}'", line_of("name"), c.name));
    c.force = cs.size() < symbols().f.size()
                  ? symbols().f[cs.size()]
                  : declare_symbol(fmt::format("f{}", cs.size() + 1), "", where);
    c.x = parse_expr(str("x"), line_of("x"));
    c.z = parse_expr(str("z"), line_of("z"));
    refuse_loads(c.x, c.name, line_of("x"), forces);
    refuse_loads(c.z, c.name, line_of("z"), forces);
    const toml::node* nn = t.get("n");
    if (nn && nn->is_integer() && (nn->as_integer()->get() == 1 || nn->as_integer()->get() == -1)) {
      c.n = static_cast<int>(nn->as_integer()->get());
    } else if (nn && nn->is_string()) {
      c.n = parse_expr(nn->as_string()->get(), line_of("n"));
      refuse_loads(c.n, c.name, line_of("n"), forces);
      if (c.n.is_zero()) throw InputError(line_of("n") + ": a normal direction n may not be 0");
    } else {
      throw InputError(line_of("n") + ": contact needs n = 1 or n = -1 (or an expression)");
    }
    if (t.contains("tied_to")) {
      ties.emplace_back(str("tied_to"), line_of("tied_to"));
      const std::string ratio = str("ratio");
      c.ratio = parse_expr(ratio, line_of("ratio"));
      refuse_loads(c.ratio, c.name, line_of("ratio"), forces);
      require_positive_ratio(c.ratio, ratio, line_of("ratio"));
    } else {
      if (t.contains("ratio"))
        throw InputError(line_of("ratio") + ": 'ratio' needs 'tied_to' (the force it scales)");
      ties.emplace_back("", where);
    }
    cs.push_back(c);
  }
  for (std::size_t i = 0; i < cs.size(); ++i) {
    if (ties[i].first.empty()) continue;
    for (std::size_t j = 0; j < cs.size(); ++j)
      if (cs[j].name == ties[i].first) cs[i].tied_to = static_cast<int>(j);
    if (cs[i].tied_to < 0 || cs[i].tied_to == static_cast<int>(i))
      throw InputError(fmt::format("{}: tied_to '{}' names no other contact", ties[i].second,
                                   ties[i].first));
    if (!ties[static_cast<std::size_t>(cs[i].tied_to)].first.empty())
      throw InputError(fmt::format("{}: tied_to '{}' is itself tied: tie to an untied contact",
                                   ties[i].second, ties[i].first));
  }
  return cs;
}

}  // namespace detail

ContactSet parse_contact_set_toml(const std::string& text, const std::string& path) {
  toml::table root;
  try {
    root = toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    throw InputError(fmt::format("{}:{}: {}", path, e.source().begin.line, e.description()));
  }
  for (const auto& [k, v] : root)
    if (k.str() != "name" && k.str() != "contact" && k.str() != "symbols")
      throw InputError(fmt::format("{}:{}: unknown top-level key '{}' (expected name, symbols, "
                                   "[[contact]])",
                                   path, v.source().begin.line, k.str()));
  ContactSet set;
  set.name = root["name"].value_or(std::string("contact set"));
  detail::declare_symbols(root.get("symbols"), path);
  set.contacts = detail::parse_contacts(root.get("contact"), path, path + ":1");
  return set;
}

ContactSet read_contact_set(const std::string& path) {
  return parse_contact_set_toml(read_text_file(path, "contacts file"), path);
}

}  // namespace dualpeg::verify
