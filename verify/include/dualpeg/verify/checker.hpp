// dualpeg verify — judging the paper's derivation, step by step.
//
// For each step of derivations/*.toml the checker derives the correct form
// from lib's contact model and compares it with the print:
//   row          the model's equilibrium row of the section's mode, in the
//                section's stated moment convention (proportional rows agree);
//   convention   the stated ↶+/↷+ against the physical sites: read in that
//                convention, the moment row must put every contact where the
//                model has it (mouth contacts at z = −l, above the tips);
//   arms         each arm against |x| or |z| of the contact it multiplies;
//   consequence  premises substituted (and solved with lsolve), difference
//                normalised to zero — once from the printed premises ("follows")
//                and once from the corrected premises ("holds");
//   definition   the defined quantity's meaning evaluated on the model line;
//   claim        evaluated on the model lines (derivatives, apexes, signs).
// A failing step gets the model's form; every step after a failing premise is
// marked "inherits" (wrong, as the printed premise gives) or "recovers".
//
// Typical use:
//   auto files = load_derivations(dir);
//   CheckReport rep = check(files);          // symbolic
//   rep.numeric = cross_check(files, rep);   // numeric.hpp
#pragma once

#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dualpeg/verify/derivation.hpp"

namespace dualpeg::verify {

// What a failing premise does to a step resting on it: nothing (no failing
// premise, or the step is right), it inherits the error (wrong, as the printed
// premise gives), it recovers (right all the same), or it makes a new error
// (wrong, and not as the printed premises give). Printed "", "inherits",
// "recovers", "new error".
enum class Inheritance { None, Inherits, Recovers, NewError };
std::string_view inheritance_name(Inheritance i);
// The name comparisons and printing the verdict tests use (`== "inherits"`).
bool operator==(Inheritance i, std::string_view name);
std::ostream& operator<<(std::ostream& os, Inheritance i);

struct StepResult {
  std::string id, section;
  Kind kind = Kind::Consequence;
  std::string where;
  std::string printed_latex, printed_text;  // as printed (LaTeX) and as read (GiNaC syntax)
  bool unparsed = false;
  bool holds = false;
  std::optional<bool> follows;   // follows from the printed premises (consequence, definition)
  std::optional<bool> corrected_holds;  // claim: holds once its premises are corrected
  std::string derived_text, derived_latex;  // the model's correct form
  std::string note;              // one line: why it fails / how it was read
  std::string what;              // a failing step: what is wrong, in words, when the
                                 // checker can tell ("printed mu*r*f2 where
                                 // mu*r_c*f2 is meant"); "" otherwise
  Inheritance inheritance = Inheritance::None;
  std::vector<std::string> failed_premises;
  // The print against its transcription (transcription.cpp): true when the
  // LaTeX, read as printed (latex.hpp), says what `printed` says; false: a
  // transcription error; nullopt: the LaTeX cannot be read as printed (the
  // reason in latex_note) or the step has none (a claim in words).
  std::optional<bool> latex_agrees;
  std::string latex_note;
  std::string latex_read;        // the LaTeX as read, GiNaC syntax ("" when unreadable)
};

struct NumericResult {
  std::string id, section, quantity;   // quantity: slope, intercept, x, value
  long samples = 0;
  double printed_max_abs = 0, printed_max_rel = 0;    // print vs numeric model
  double derived_max_abs = 0, derived_max_rel = 0;    // checker's form vs numeric model
  double transcription_max_abs = 0;                   // this file vs lib/paper.hpp
  long disagreeing_samples = 0;  // samples where the print misses the model beyond round-off
  bool agrees = false;           // no such sample
};

struct SectionSummary {
  std::string section, title;
  int steps = 0, hold = 0, fail = 0;
  std::vector<const StepResult*> failing;
};

// Counts of StepResult::latex_agrees over a report.
struct LatexSummary {
  int agree = 0, disagree = 0, unreadable = 0, no_latex = 0;
  std::vector<const StepResult*> disagreeing, unreadable_steps;
};

struct Coverage;  // coverage.hpp

struct CheckReport {
  std::string title;                  // the manifest's title and authors ("" when none)
  std::vector<std::string> authors;
  std::vector<StepResult> steps;
  LatexSummary latex() const;
  std::vector<NumericResult> numeric;
  std::shared_ptr<const Coverage> coverage;  // with --paper: which display equations are checked
  std::vector<SectionSummary> summary() const;
  const StepResult* find(const std::string& id) const;
};

struct CheckOptions {
  // Search each failing step for the single slip that explains it (a sign, a
  // term, one symbol for another) and say it in words. Off: verdicts and
  // correct forms only — what benchmarks/sympy_check.py does, for a like-for-
  // like timing. The verdicts are the same either way.
  bool explain_failures = true;
};

// Checks every step symbolically. Throws InputError for a step that cannot be
// judged as written (e.g. a consequence whose premises cannot be solved),
// naming its file:line.
CheckReport check(const std::vector<SectionFile>& files, const CheckOptions& options = {});

// Reads each step's LaTeX and compares it with its transcription: fills
// latex_agrees, latex_note and latex_read of every result (check() calls it).
void check_transcriptions(const std::vector<SectionFile>& files, CheckReport& report);

// The sliding line of a section's mode (tilt "+", or "−" when minus) with
// symbolic k, q, normalised by r — the model's closed form.
SymbolicLine model_line(const SectionFile& f, bool minus = false);

}  // namespace dualpeg::verify
