// The one symbol table of the checker: the built-in names of lib's model, the
// names manifests declare, and the scope of a derivation folder (expr.hpp).
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include "dualpeg/errors.hpp"
#include "dualpeg/verify/expr.hpp"

namespace dualpeg::verify {

using namespace GiNaC;

namespace {

// The built-in vocabulary, one row a name, in the printer's order: the
// parameters first (a product prints as mu*k*l*Sp*…), then the variables
// (M, Y, Fz … after them). `model`: the contact model itself speaks of the
// name, so every derivation folder may use it undeclared (model_names()).
// Names a manifest declares beyond these print after the parameters, by name.
enum class Role { Parameter, Variable };
struct Builtin {
  const char* name;
  const char* latex;  // "" when it is the name
  Role role;
  bool model;
};
constexpr Role P = Role::Parameter, V = Role::Variable;
constexpr Builtin kBuiltins[] = {
    {"mu", "\\mu", P, true},      {"k", "", P, false},         {"q", "", P, false},
    {"lambda", "\\lambda", P, true}, {"l", "", P, true},       {"Sp", "S_p", P, false},
    {"Sh", "S_h", P, false},       {"d", "", P, false},         {"r", "", P, true},
    {"r1", "r_1", P, false},       {"r2", "r_2", P, false},     {"M", "", V, true},
    {"Y", "", V, true},            {"Fz", "F_z", V, true},      {"Fx", "F_x", V, true},
    {"X", "", V, true},            {"f1", "f_1", V, false},     {"f2", "f_2", V, false},
    {"f3", "f_3", V, false},       {"f4", "f_4", V, false},
};
constexpr int kRankStep = 10;  // room between two rows for the printer's blocks

}  // namespace

Symbols::Symbols() {
  for (const Builtin& b : kBuiltins)
    table[b.name] = *b.latex ? symbol(b.name, b.latex) : symbol(b.name);
  const auto get = [&](const std::string& n) { return ex_to<symbol>(table.at(n)); };
  mu = get("mu"), l = get("l"), r = get("r"), r1 = get("r1"), r2 = get("r2"), d = get("d");
  Sp = get("Sp"), Sh = get("Sh"), k = get("k"), q = get("q"), lambda = get("lambda");
  Fx = get("Fx"), Fz = get("Fz"), M = get("M"), X = get("X"), Y = get("Y");
  for (int i = 0; i < 4; ++i) f[i] = get(fmt::format("f{}", i + 1));
}

int display_rank(const std::string& name) {
  static const std::map<std::string, int> ranks = [] {
    std::map<std::string, int> out;
    int parameter = 0, variable = kVariableRank;
    for (const Builtin& b : kBuiltins)
      out[b.name] = (b.role == Role::Parameter ? parameter : variable) += kRankStep;
    return out;
  }();
  if (const auto it = ranks.find(name); it != ranks.end()) return it->second;
  // A contact set's fifth force and beyond (f5 …) are variables too.
  if (name.size() > 1 && name[0] == 'f' &&
      std::all_of(name.begin() + 1, name.end(), [](char ch) { return std::isdigit(static_cast<unsigned char>(ch)); }))
    return kVariableRank + kRankStep * 100;
  return kOtherRank;
}

const Symbols& symbols() {
  static const Symbols s;
  return s;
}

namespace {
GiNaC::symtab& mutable_table() {
  static GiNaC::symtab t = symbols().table;
  return t;
}
}  // namespace

const GiNaC::symtab& symbol_table() { return mutable_table(); }

GiNaC::symbol declare_symbol(const std::string& name, const std::string& latex,
                             const std::string& where) {
  const bool identifier =
      !name.empty() && std::isalpha(static_cast<unsigned char>(name[0])) &&
      std::all_of(name.begin(), name.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
      });
  if (!identifier || name.size() > 32)
    throw InputError(fmt::format("{}: symbol name '{}' is not a name (a letter, then letters, "
                                 "digits or '_'; at most 32)",
                                 where, name.substr(0, 40)));
  auto& t = mutable_table();
  if (const auto it = t.find(name); it != t.end()) return ex_to<symbol>(it->second);
  if (t.size() >= 512) throw InputError(fmt::format("{}: more than 512 symbols", where));
  const symbol s = latex.empty() ? symbol(name) : symbol(name, latex);
  t[name] = s;
  return s;
}

namespace {
thread_local const std::set<std::string>* active_scope = nullptr;
}  // namespace

SymbolScope::SymbolScope(std::set<std::string> names) {
  if (active_scope) throw SolverError("symbol scopes do not nest");
  active_scope = new std::set<std::string>(std::move(names));
}
SymbolScope::~SymbolScope() {
  delete active_scope;
  active_scope = nullptr;
}

bool in_scope(const std::string& name) { return !active_scope || active_scope->contains(name); }

void collect_symbols(const ex& e, std::set<ex, ex_is_less>& out) {
  for (const_preorder_iterator it = e.preorder_begin(); it != e.preorder_end(); ++it)
    if (is_a<symbol>(*it)) out.insert(*it);
}

std::vector<symbol> by_name(const std::set<ex, ex_is_less>& names) {
  std::vector<symbol> vars;
  for (const auto& n : names) vars.push_back(ex_to<symbol>(n));
  std::sort(vars.begin(), vars.end(),
            [](const symbol& a, const symbol& b) { return a.get_name() < b.get_name(); });
  return vars;
}

const std::vector<std::string>& model_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const Builtin& b : kBuiltins)
      if (b.model) out.push_back(b.name);
    return out;
  }();
  return names;
}

}  // namespace dualpeg::verify
