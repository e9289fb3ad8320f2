// dualpeg verify (internal) — the judges of the steps and what they share.
//
// checker.cpp walks the steps in order and hands each to the judge of its
// kind (one file each in this folder: row.cpp, convention.cpp, arms.cpp,
// consequence.cpp, definition.cpp, gap.cpp, approximation.cpp, claim.cpp,
// sampled_claim.cpp). A judge reads the shared Context — the prepared
// sections (section.cpp) and the verdicts of the earlier steps (premises in
// context.cpp) — and writes the step's StepResult and its State: whether it
// holds and what it says once corrected, which later steps rest on.
//
// Typical use (checker.cpp):
//   Context cx(files, options);
//   State state = State::of(f, st);
//   std::visit([&](const auto& kind) { judge(cx, f, st, kind, res, state); }, st.body);
//   cx.record(st.id, std::move(state));
#pragma once

#include <functional>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "dualpeg/errors.hpp"
#include "dualpeg/verify/checker.hpp"
#include "slip_search.hpp"

namespace dualpeg::verify {

// ---- a section's contact model (section.cpp) ------------------------------

// What the steps of one section are judged against: its contact set and
// sliding lines (both tilts), the correct arm of each printed arm name, and
// the moment convention in which its printed moment row is physical.
struct Section {
  const SectionFile* file = nullptr;
  std::vector<SymbolicContact> plus, minus;
  SymbolicLine line_plus, line_minus;
  GiNaC::exmap arms;                 // printed arm name → correct arm
  std::map<std::string, std::string> arm_notes;  // arm name → what it is the arm of
  const Step* moment_row = nullptr;
  int physical_sign = 0;             // convention in which the printed row is physical (0: none)
  std::string implied_note;          // what the row implies in the stated convention
};

// Prepares f's section: lines, arms (from the moment row and its arms step)
// and the physical convention. f must have a contact set.
Section prepare_section(const SectionFile& f);

// An arms chain names arms and one value, in any order: r_b = r_d = Sp/2 - r,
// r_c = Sp/2 - r = r_d (§2.5). The arms are the chain's symbols that occur in
// `row`; the value is the last element that is not one.
struct ArmChain {
  std::vector<GiNaC::ex> names;
  GiNaC::ex value;
};
ArmChain arm_chain(const Equation& eq, const GiNaC::ex& row);

// The step of f with this id, nullptr when none.
const Step* find_step(const SectionFile& f, const std::string& id);
// The moment sign a moment row of f states: +1 (↶+) for convention "ccw",
// else its convention step's.
int stated_sign(const SectionFile& f, const Step::Row& row);

// ---- the chain of verdicts ------------------------------------------------

// One judged step as later steps see it: whether it holds, its print, and
// its corrected form (the model's, when it fails).
struct State {
  const Step* step = nullptr;
  const SectionFile* file = nullptr;
  bool holds = false;
  std::vector<Equation> printed, corrected;
  static State of(const SectionFile& f, const Step& st) {
    return {&st, &f, false, st.printed, st.printed};
  }
};

// A step's premises: NAME = value bindings, and equations (expr = 0) to
// solve for the unknowns (M when none are named).
struct Premises {
  GiNaC::exmap map;
  std::vector<GiNaC::ex> to_solve;
  std::vector<GiNaC::symbol> unknowns;
};

// ---- the shared context (context.cpp) -------------------------------------

class Context {
 public:
  // Prepares every section with a contact set. Throws InputError naming the
  // file when one cannot be judged.
  Context(const std::vector<SectionFile>& files, const CheckOptions& options);
  Context(const Context&) = delete;  // the slip search holds `this`
  Context& operator=(const Context&) = delete;

  // The contact model of f's section; InputError when the manifest gives none.
  const Section& section_of(const SectionFile& f) const;
  // The section `name` a claim of step st refers to; InputError when unknown.
  const Section& section_of(const Step& st, const std::string& name) const;

  // The verdict of an earlier step, and recording one.
  const State& state(const std::string& id) const { return states_.at(id); }
  void record(const std::string& id, State state) { states_[id] = std::move(state); }

  // e with the section's correct arms, in the model's terms (in_model_terms);
  // zero: that is identically zero.
  GiNaC::ex model_terms(const GiNaC::ex& e, const SectionFile& f) const;
  bool zero(const GiNaC::ex& e, const SectionFile& f) const;

  // The premises of st (its rests_on as printed, or corrected) and a
  // consequence's own `given`, to be solved for `unknowns`; an equation with
  // an unknown in it is solved, not bound. The names in `keep` stay unbound.
  Premises gather(const Step& st, bool corrected, const std::vector<GiNaC::symbol>& unknowns = {},
                  const std::set<GiNaC::ex, GiNaC::ex_is_less>& keep = {}) const;
  // The premise map plus what lsolve gives for the unknowns from the
  // equations that are not NAME = …. Throws InputError naming st.
  GiNaC::exmap solved_map(const Step& st, const Premises& p) const;
  // M(Fx, Fz) on the line that st's premises give.
  GiNaC::ex premise_moment(const Step& st, bool corrected) const;

  // The slip that explains a wrong print, in words ("" when none is found
  // or the options say not to look): slip_search.hpp. residual(candidate) is
  // zero exactly when the candidate is right; *fixed gets the mended print.
  std::string explain(const SectionFile& f, const Step& st, const GiNaC::ex& printed,
                      const std::function<GiNaC::ex(const GiNaC::ex&)>& residual,
                      GiNaC::ex* fixed = nullptr) const;

 private:
  std::map<std::string, Section> sections_;
  std::map<std::string, State> states_;
  CheckOptions options_;
  mutable SlipSearch slips_;

  // The terms of st's premises as printed (to prefer the swap the derivation
  // itself uses, r_c over r_b when both have the value Sp/2 + r).
  std::set<std::string> premise_terms(const Step& st) const;
};

// e with m substituted until nothing changes (at most 10 rounds).
GiNaC::ex substituted(const GiNaC::ex& e, const GiNaC::exmap& m);

// ---- what the judges show (common.cpp) -------------------------------------

// "a; b", leaving out an empty part.
std::string append(const std::string& a, const std::string& b);
// "ccw (↶+)" for +1, "cw (↷+)" for −1.
std::string conv_symbol(int sign);
// M, Fx, Fz, f1 … f4: the order rows and relations are collected in.
GiNaC::lst main_vars();
// The paper's terms of a step's print (λ, d, Sp/(4r), r for unequal pegs),
// and λ alone (with the mean r for unequal pegs).
PaperTerms terms_of(const Step& st, const SectionFile& f);
PaperTerms with_lambda(Pegs pegs = Pegs::Equal);

// lhs = value in the paper's terms: a line as m·Fx/Fz + c, a relation in the
// forces collected in them.
struct Display {
  std::string text, latex;
  GiNaC::ex value;  // the form shown
};
Display show(const GiNaC::ex& lhs, const GiNaC::ex& value, const PaperTerms& t);
// res's derived form: the equations, as text and LaTeX.
void set_derived(StepResult& res, const std::vector<Equation>& eqs);

// ---- the judges, one per kind ----------------------------------------------
// judge(…, step, its kind's fields, …) fills res (holds, follows, derived form,
// note, what) and, when the step fails, state.corrected. checker.cpp calls
// the one of the step's kind (std::visit on Step::body).

void judge(const Context& cx, const SectionFile& f, const Step& st, const Step::Row& row,
           StepResult& res, State& state);                       // row.cpp
void judge(const Context& cx, const SectionFile& f, const Step& st,
           const Step::Convention& conv, StepResult& res, State& state);  // convention.cpp
void judge(const Context& cx, const SectionFile& f, const Step& st, const Step::Arms& arms,
           StepResult& res, State& state);                       // arms.cpp
void judge(const Context& cx, const SectionFile& f, const Step& st,
           const Step::Consequence& c, StepResult& res, State& state);  // consequence.cpp
void judge(const Context& cx, const SectionFile& f, const Step& st,
           const Step::Definition& d, StepResult& res, State& state);   // definition.cpp
void judge(const Context& cx, const SectionFile& f, const Step& st,
           const Step::Approximation& a, StepResult& res, State& state);  // approximation.cpp
void judge(const Context& cx, const SectionFile& f, const Step& st, const Step::Claim& c,
           StepResult& res, State& state);                       // claim.cpp

// A definition of meaning "gap" (the definition judge hands it over): gap.cpp.
void judge_gap(const Step& st, const Step::Definition& d, StepResult& res, State& state);
// Claims "least" and "wedging", decided on random samples (the claim judge
// hands them over): sampled_claim.cpp.
void judge_sampled_claim(const Context& cx, const Step& st, const Step::Claim& c,
                         StepResult& res);

}  // namespace dualpeg::verify
