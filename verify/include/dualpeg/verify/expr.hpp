// dualpeg verify — the symbols of the paper, parsing, pretty printing and fast
// numeric evaluation of GiNaC expressions.
//
// One symbol table for the whole checker (GiNaC's parser would otherwise make a
// fresh symbol for every name and expressions that look alike would not
// cancel). Names as the derivation files write them: mu, l, r, r1, r2, d, Sp,
// Sh, k, q, lambda, Fx, Fz, M, X, Y, A, B, alpha, beta, gamma, zeta, f1..f4 and
// the moment arms r_a..r_f. Each prints in LaTeX as the paper writes it.
//
// Typical use:
//   const auto& s = dualpeg::verify::symbols();
//   GiNaC::ex e = dualpeg::verify::parse_expr("M - mu*f1*r_a", "2.2.toml:12");
//   std::string tex = dualpeg::verify::to_latex(e);
#pragma once

#include <ginac/ginac.h>

#include "dualpeg/verify/evaluate.hpp"  // Compiled, the one expression compiler

#include <array>
#include <functional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace dualpeg::verify {

// The built-in names: lib's model (geometry mu l r r1 r2 d Sp Sh lambda, the
// ties k q, the wrench Fx Fz M, the diagram's X Y, the forces f1 … f4).
// A paper's own names (its arms, coefficients A, B, alpha …) are its manifest's.
struct Symbols {
  GiNaC::symbol mu, l, r, r1, r2, d, Sp, Sh, k, q, lambda, Fx, Fz, M, X, Y;
  std::array<GiNaC::symbol, 4> f;    // f1 … f4
  GiNaC::symtab table;               // name → symbol, for the parser
  Symbols();
};
const Symbols& symbols();

// The names every reader knows: symbols() and those declared since. A
// derivation folder's manifest and a contact set declare their own names
// (kappa, h, t_1 …); one name is one symbol for the whole process, so that
// expressions read from different files cancel.
const GiNaC::symtab& symbol_table();
// The symbol called `name` (made with LaTeX name `latex` if it is new).
// Throws InputError "where: …" for a name that is not an identifier.
GiNaC::symbol declare_symbol(const std::string& name, const std::string& latex = "",
                             const std::string& where = "symbol");

// The names a derivation folder's steps may use while its files are read
// (paper.hpp's load_derivation_folder opens one): its manifest's [[symbol]]
// list, the model's own names (model_names()) and the forces of its contact
// sets. Outside a scope — and for a manifest that declares no symbols —
// every known name is readable: the built-in names of symbols() (lib's model:
// its geometry, ties, wrench and forces) and every name declared so far (a
// section file of the paper read alone needs the paper's manifest read
// first, for r_a, A, alpha …). Scopes do not nest; one per thread.
class SymbolScope {
 public:
  explicit SymbolScope(std::set<std::string> names);
  ~SymbolScope();
  SymbolScope(const SymbolScope&) = delete;
  SymbolScope& operator=(const SymbolScope&) = delete;
};
// Whether the readers accept `name` now: no scope is open, or it holds the name.
bool in_scope(const std::string& name);
// Every symbol of e, into out; and a set of them in name order (a set of ex
// is in hash order, not the same from run to run).
void collect_symbols(const GiNaC::ex& e, std::set<GiNaC::ex, GiNaC::ex_is_less>& out);
std::vector<GiNaC::symbol> by_name(const std::set<GiNaC::ex, GiNaC::ex_is_less>& names);
// mu, lambda, l, r, M, Y, Fz, Fx, X: what the contact model itself speaks of.
const std::vector<std::string>& model_names();
// Where the printer puts a symbol called `name` in a product or sum: the
// built-in parameters in their order (symbols.cpp's table), then every other
// name (kOtherRank, by name), then the variables (>= kVariableRank: the wrench,
// the diagram's axes and the contact forces f1, f2 …).
inline constexpr int kOtherRank = 500, kVariableRank = 1000;
int display_rank(const std::string& name);

// Limits of every expression reader (GiNaC syntax and LaTeX): the readers
// recurse, so a hostile file nested 10^4 deep would overflow the stack.
inline constexpr std::size_t kMaxExpressionLength = 4000;  // one side of an equation
inline constexpr std::size_t kMaxEquationLength = 16000;   // a step's whole text or LaTeX
inline constexpr int kMaxNesting = 64;                     // brackets (), [], {}
inline constexpr int kMaxSignRun = 4;                      // signs in a row: "- - -x"
inline constexpr int kMaxPowers = 64;                      // '^' in one text
// Throws InputError "where: …" when text breaks one of the limits above
// (max_length: kMaxExpressionLength or kMaxEquationLength).
void check_reader_limits(std::string_view text, const std::string& where, std::size_t max_length);

// Parses one expression with the shared symbol table (strict: unknown names
// are errors). Throws InputError "where: cannot read 'text': reason".
GiNaC::ex parse_expr(const std::string& text, const std::string& where);

// An equation lhs = rhs[0] = rhs[1] = … (a chain, as the paper prints them).
struct Equation {
  GiNaC::ex lhs;
  std::vector<GiNaC::ex> rhs;
  GiNaC::ex last() const { return rhs.back(); }
};
// Parses "a = b = c, d = e": comma-separated chains at bracket depth 0. Every
// chain needs an '=' (a row is "expr = 0"); '==' and empty sides are refused.
// Throws InputError.
std::vector<Equation> parse_equations(const std::string& text, const std::string& where);

// normal() of e after expanding; true when it is identically zero.
bool is_identically_zero(const GiNaC::ex& e);

// The paper's abbreviations a print uses, so that a correct form can be shown
// in the same terms: λ for l/(2rμ), d for 2r (with Sp/d as one block), the
// block Sp/(4r), and (unequal pegs) r for (r1 + r2)/2.
struct PaperTerms {
  bool lambda = false, d = false, sp_4r = false, mean_r = false;
};
// Which of them the text of a print (GiNaC syntax) uses.
PaperTerms paper_terms_of(const std::string& printed_text, bool unequal_pegs);

// A short form for people, equal to e: written in the paper's terms `t`, one
// fraction brought to a common denominator, its numerator split into the
// monomials of `vars` (those that occur; then the blocks Sp/d or Sp/(4r), Sp
// and λ), a factor common to all of them kept outside, every coefficient
// factored: -mu*(1 + lambda + Sp/d), (1 - k)/(1 + k)*Sp/(4*r) + lambda.
GiNaC::ex readable(const GiNaC::ex& e, const PaperTerms& t, const GiNaC::lst& vars = {});
// A symbol that prints as the block Fx/Fz (LaTeX \frac{F_x}{F_z}) after the
// rest of its term: a line shown as m·Fx/Fz + c. For display only.
const GiNaC::symbol& fx_over_fz();
// readable() without abbreviations.
GiNaC::ex pretty(const GiNaC::ex& e, const GiNaC::lst& vars);

// The one printer of the checker (plain text in GiNaC syntax, and LaTeX). The
// output depends only on the expression, never on GiNaC's hash order of terms:
// the same input prints byte for byte the same in every run. Sums print as
// "a - b" (never "-b + a"), products with the paper's parameters first and the
// forces last (mu*r_c*f2), negative powers as a denominator (Sp/(2*r*(1 + k)),
// never r^(-1)), a sum factor primitive with the sign of most of its terms
// ((1 - q), 2*(r1 + r2)). The text re-parses to the same expression.
std::string to_text(const GiNaC::ex& e);
std::string to_latex(const GiNaC::ex& e);
// ±1: a sum that is a factor prints as canonical_sign(sum) · (the sum with its
// terms' signs as printed). GiNaC may store (a - b)·x as −(b − a)·x.
int canonical_sign(const GiNaC::ex& sum);
std::string to_text(const Equation& eq);
std::string to_latex(const Equation& eq);
// Equations joined as printed in a list: "a = b, c = d" (LaTeX: ",\; ").
std::string to_text(const std::vector<Equation>& eqs);
std::string to_latex(const std::vector<Equation>& eqs);

}  // namespace dualpeg::verify
