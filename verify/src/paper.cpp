#include "dualpeg/verify/paper.hpp"
#include "text_file.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <optional>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <toml++/toml.h>
#include <tuple>

#include "contact_toml.hpp"
#include "dualpeg/errors.hpp"

namespace dualpeg::verify {

using namespace GiNaC;

namespace {

std::string at(const std::string& path, const toml::node& n) {
  return fmt::format("{}:{}", path, n.source().begin.line);
}

std::string slurp(const std::string& path) { return read_text_file(path, "derivation file"); }

void only_keys(const toml::table& t, const std::string& path, const std::set<std::string>& keys,
               const std::string& what) {
  for (const auto& [k, v] : t)
    if (!keys.contains(std::string(k.str()))) {
      std::string list;
      for (const auto& key : keys) list += (list.empty() ? "" : ", ") + key;
      throw InputError(fmt::format("{}: unknown key '{}' in {} (expected {})", at(path, v), k.str(),
                                   what, list));
    }
}

std::string string_at(const toml::table& t, const std::string& key, const std::string& path,
                      const std::string& where, bool required) {
  const toml::node* n = t.get(key);
  if (!n) {
    if (required) throw InputError(fmt::format("{}: expected '{}' (a string)", where, key));
    return "";
  }
  if (!n->is_string()) throw InputError(fmt::format("{}: '{}' must be a string", at(path, *n), key));
  return n->as_string()->get();
}

}  // namespace

Paper read_manifest(const std::string& path) {
  toml::table root;
  try {
    root = toml::parse(slurp(path), path);
  } catch (const toml::parse_error& e) {
    throw InputError(fmt::format("{}:{}: {}", path, e.source().begin.line, e.description()));
  }
  only_keys(root, path, {"title", "authors", "symbol", "section", "not_checked"}, "the manifest");
  struct {
    Paper paper;
  } d;
  d.paper.path = path;
  d.paper.title = string_at(root, "title", path, path + ":1", true);
  if (const toml::node* a = root.get("authors")) {
    const toml::array* arr = a->as_array();
    if (!arr) throw InputError(at(path, *a) + ": authors = [\"name\", …]");
    for (const auto& e : *arr) {
      if (!e.is_string()) throw InputError(at(path, e) + ": each author is a string");
      d.paper.authors.push_back(e.as_string()->get());
    }
  }
  const auto tables = [&](const char* key) -> const toml::array* {
    const toml::node* n = root.get(key);
    if (!n) return nullptr;
    if (!n->is_array_of_tables())
      throw InputError(fmt::format("{}: expected [[{}]] tables", at(path, *n), key));
    return n->as_array();
  };
  // Bounds are read once every symbol is declared: a bound may name a later one.
  std::vector<std::tuple<symbol, std::string, std::string>> bounds;  // symbol, text, where
  if (const auto* syms = tables("symbol"))
    for (const auto& n : *syms) {
      const toml::table& t = *n.as_table();
      const std::string where = at(path, n);
      only_keys(t, path, {"name", "latex", "meaning", "domain", "at_least"}, "a [[symbol]]");
      SymbolInfo si{string_at(t, "name", path, where, true), string_at(t, "latex", path, where, false),
                    string_at(t, "meaning", path, where, false)};
      const symbol s = declare_symbol(si.name, si.latex, where);
      // A name the model already has keeps its LaTeX: the manifest must agree.
      std::ostringstream os;
      os << GiNaC::latex << ex(s);
      if (!si.latex.empty() && os.str() != si.latex)
        throw InputError(fmt::format("{}: symbol '{}' is printed '{}' by the checker, not '{}'",
                                     where, si.name, os.str(), si.latex));
      if (t.get("domain")) {
        const std::string dom = string_at(t, "domain", path, where, false);
        if (dom != "positive")
          throw InputError(fmt::format("{}: domain of '{}' must be \"positive\" (got '{}'); leave "
                                       "it out for a symbol of any sign",
                                       at(path, *t.get("domain")), si.name, dom.substr(0, 40)));
        d.paper.domain.positive.push_back(s);
      }
      if (t.get("at_least"))
        bounds.emplace_back(s, string_at(t, "at_least", path, where, false),
                            fmt::format("{}: at_least of '{}'", at(path, *t.get("at_least")), si.name));
      d.paper.symbols.push_back(std::move(si));
    }
  for (const auto& [s, text, where] : bounds) {
    const ex b = parse_expr(text, where);
    std::set<ex, ex_is_less> names;
    collect_symbols(b, names);
    for (const symbol& x : by_name(names))
      if (std::none_of(d.paper.symbols.begin(), d.paper.symbols.end(),
                       [&](const SymbolInfo& si) { return si.name == x.get_name(); }))
        throw InputError(fmt::format("{}: uses '{}', which the manifest does not declare", where,
                                     x.get_name()));
    if (b.has(s))
      throw InputError(fmt::format("{}: a bound must not contain the symbol itself", where));
    for (const auto& [other, ob] : d.paper.domain.at_least)
      if (b.has(other) || ob.has(s))
        throw InputError(fmt::format("{}: the bounds of '{}' and '{}' refer to each other; give "
                                     "bounds in symbols that have none",
                                     where, s.get_name(), other.get_name()));
    d.paper.domain.at_least.emplace_back(s, b);
  }
  if (const auto* nc = tables("not_checked"))
    for (const auto& n : *nc) {
      const toml::table& t = *n.as_table();
      const std::string where = at(path, n);
      only_keys(t, path, {"latex", "reason"}, "a [[not_checked]]");
      d.paper.not_checked.push_back({string_at(t, "latex", path, where, true),
                                     string_at(t, "reason", path, where, true), where});
    }
  if (const auto* secs = tables("section"))
    for (const auto& n : *secs) {
      const toml::table& t = *n.as_table();
      const std::string where = at(path, n);
      only_keys(t, path, {"id", "model", "mirror", "contact"}, "a [[section]]");
      const std::string id = string_at(t, "id", path, where, true);
      SectionContacts e;
      exmap mirror;  // names the other tilt exchanges
      e.where = where;
      if (const std::string m = string_at(t, "model", path, where, false); !m.empty()) {
        try {
          e.mode = parse_mode(m);
        } catch (const InputError& err) {
          throw InputError(fmt::format("{}: model: {}", at(path, *t.get("model")), err.what()));
        }
      }
      if (const toml::node* mir = t.get("mirror")) {
        const toml::array* pairs = mir->as_array();
        if (!pairs) throw InputError(at(path, *mir) + ": mirror = [[\"r1\", \"r2\"], …]");
        for (const auto& p : *pairs) {
          const toml::array* pr = p.as_array();
          if (!pr || pr->size() != 2 || !(*pr)[0].is_string() || !(*pr)[1].is_string())
            throw InputError(at(path, *mir) + ": each mirror entry is a pair of names");
          const ex a = parse_expr((*pr)[0].as_string()->get(), at(path, *mir));
          const ex b = parse_expr((*pr)[1].as_string()->get(), at(path, *mir));
          if (!is_a<symbol>(a) || !is_a<symbol>(b))
            throw InputError(at(path, *mir) + ": mirror exchanges names, not expressions");
          mirror[a] = b;
          mirror[b] = a;
        }
      }
      e.contacts = detail::parse_contacts(t.get("contact"), path, where);
      e.mirrored = mirror_x(e.contacts);
      for (auto& c : e.mirrored) {
        c.x = c.x.subs(mirror);
        c.z = c.z.subs(mirror);
        c.ratio = c.ratio.subs(mirror);
      }
      if (!d.paper.sections.emplace(id, std::move(e)).second)
        throw InputError(fmt::format("{}: section '{}' is given twice", where, id));
    }
  return d.paper;
}

std::vector<SectionFile> link_with_paper(std::vector<SectionFile> files, const Paper& paper) {
  for (auto& f : files) {
    f.domain = paper.domain;
    const auto it = paper.sections.find(f.section);
    if (it == paper.sections.end()) continue;
    f.contacts = it->second.contacts;
    f.mirrored = it->second.mirrored;
    f.mode = it->second.mode;
  }
  return link_derivations(std::move(files));
}

Derivation load_derivation_folder(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw InputError(fmt::format("{}: not a directory of derivation files", dir));
  const std::string path = (fs::path(dir) / "paper.toml").string();
  if (!fs::exists(path, ec))
    throw InputError(fmt::format("{}: no manifest paper.toml (title, symbols, contact sets: see "
                                 "docs/derivations.md, \"Checking your own derivation\")",
                                 dir));
  // A FIFO or device among the files would block the read or never end: a
  // folder's files must be regular files (links to them are followed).
  const auto require_regular = [&](const fs::path& p) {
    if (!fs::is_regular_file(p, ec))
      throw InputError(fmt::format("{}: not a regular file (a derivation folder holds only "
                                   "regular *.toml files)",
                                   p.string()));
  };
  require_regular(path);
  Derivation d;
  d.paper = read_manifest(path);
  std::vector<SectionFile> files;
  std::vector<fs::path> paths;
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.path().extension() == ".toml" && entry.path().filename() != "paper.toml") {
      require_regular(entry.path());
      paths.push_back(entry.path());
    }
  std::sort(paths.begin(), paths.end());
  {
    // The steps may use the manifest's names, the model's and the contacts'
    // forces; a manifest without [[symbol]] keeps every known name (expr.hpp).
    std::optional<SymbolScope> scope;
    if (!d.paper.symbols.empty()) {
      std::set<std::string> names(model_names().begin(), model_names().end());
      for (const auto& si : d.paper.symbols) names.insert(si.name);
      for (const auto& [id, e] : d.paper.sections)
        for (const auto& c : e.contacts) names.insert(c.force.get_name());
      scope.emplace(std::move(names));
    }
    for (const auto& p : paths) files.push_back(parse_section_toml(slurp(p.string()), p.string()));
  }
  if (files.empty())
    throw InputError(fmt::format("{}: no section files (*.toml) besides paper.toml", dir));
  for (const auto& [id, e] : d.paper.sections) {
    const auto& section = id;  // clang 14 cannot capture a structured binding (C++20 P1091, clang 16)
    if (std::none_of(files.begin(), files.end(), [&](const SectionFile& f) { return f.section == section; }))
      throw InputError(fmt::format("{}: section '{}' has no step file in {}", e.where, id, dir));
  }
  d.files = link_with_paper(std::move(files), d.paper);
  return d;
}

}  // namespace dualpeg::verify
