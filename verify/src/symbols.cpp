// The one symbol table of the checker: the built-in names of the paper, the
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

Symbols::Symbols()
    : mu("mu", "\\mu"), l("l"), r("r"), r1("r1", "r_1"), r2("r2", "r_2"), d("d"),
      Sp("Sp", "S_p"), Sh("Sh", "S_h"), k("k"), q("q"), lambda("lambda", "\\lambda"),
      Fx("Fx", "F_x"), Fz("Fz", "F_z"), M("M"), X("X"), Y("Y"), A("A"), B("B"),
      alpha("alpha", "\\alpha"), beta("beta", "\\beta"), gamma("gamma", "\\gamma"),
      zeta("zeta", "\\zeta"), m("m"), c("c") {
  for (int i = 0; i < 4; ++i)
    f[i] = symbol(fmt::format("f{}", i + 1), fmt::format("f_{}", i + 1));
  for (int i = 0; i < 6; ++i) {
    const char letter = static_cast<char>('a' + i);
    arm[i] = symbol(fmt::format("r_{}", letter), fmt::format("r_{}", letter));
  }
  for (const symbol* s : {&mu, &l, &r, &r1, &r2, &d, &Sp, &Sh, &k, &q, &lambda, &Fx, &Fz, &M,
                          &X, &Y, &A, &B, &alpha, &beta, &gamma, &zeta, &m, &c})
    table[s->get_name()] = *s;
  for (const auto& s : f) table[s.get_name()] = s;
  for (const auto& s : arm) table[s.get_name()] = s;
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

const std::vector<std::string>& model_names() {
  static const std::vector<std::string> names = {"Fx", "Fz", "M", "X", "Y",
                                                 "mu", "l",  "r", "lambda"};
  return names;
}

}  // namespace dualpeg::verify
