// Reading a user's contact set (contact_set.hpp), moved here from the `derive`
// subcommand so that `derive` and `wedge` share one reader.
#include "dualpeg/verify/contact_set.hpp"

#include <fmt/format.h>
#include <fstream>
#include <sstream>
#include <toml++/toml.h>

#include "dualpeg/errors.hpp"

namespace dualpeg::verify {

ContactSet parse_contact_set_toml(const std::string& text, const std::string& path) {
  toml::table root;
  try {
    root = toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    throw InputError(fmt::format("{}:{}: {}", path, e.source().begin.line, e.description()));
  }
  ContactSet set;
  set.name = root["name"].value_or(std::string("contact set"));
  const toml::array* arr = root["contact"].as_array();
  if (!arr || arr->empty()) throw InputError(fmt::format("{}:1: expected [[contact]] tables", path));
  std::vector<SymbolicContact>& cs = set.contacts;
  std::vector<std::pair<std::string, std::string>> ties;
  for (const auto& node : *arr) {
    const toml::table* t = node.as_table();
    const std::string where = fmt::format("{}:{}", path, node.source().begin.line);
    if (!t) throw InputError(where + ": expected a [[contact]] table");
    for (const auto& [k, v] : *t)
      if (k.str() != "name" && k.str() != "x" && k.str() != "z" && k.str() != "n" &&
          k.str() != "tied_to" && k.str() != "ratio")
        throw InputError(fmt::format("{}:{}: unknown key '{}' (expected name, x, z, n, tied_to, "
                                     "ratio)",
                                     path, v.source().begin.line, k.str()));
    const auto str = [&](const char* key) {
      const auto v = (*t)[key].value<std::string>();
      if (!v) throw InputError(fmt::format("{}: contact needs '{}' (a string)", where, key));
      return *v;
    };
    SymbolicContact c;
    c.name = str("name");
    if (cs.size() >= 4) throw InputError(where + ": at most 4 contacts (f1 … f4)");
    c.force = symbols().f[cs.size()];
    c.x = parse_expr(str("x"), where);
    c.z = parse_expr(str("z"), where);
    const auto n = (*t)["n"].value<int64_t>();
    if (!n || (*n != 1 && *n != -1)) throw InputError(where + ": contact needs n = 1 or n = -1");
    c.n = static_cast<int>(*n);
    if (t->contains("tied_to")) {
      ties.emplace_back(str("tied_to"), where);
      c.ratio = parse_expr(str("ratio"), where);
    } else {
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
  }
  return set;
}

ContactSet read_contact_set(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot open the contacts file", path));
  std::stringstream text;
  text << in.rdbuf();
  return parse_contact_set_toml(text.str(), path);
}

}  // namespace dualpeg::verify
