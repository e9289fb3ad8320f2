// dualpeg verify — the paper's derivations as data (derivations/*.toml).
//
// One file per section. Each [[step]] is one printed line of the paper, as
// printed (typos kept), with what it rests on. Format (see derivations/README
// at the top of derivations/2.1-one-point.toml):
//
//   section = "2.2"                     # any name; the manifest gives its contacts
//   title   = "two-point inner contact"
//   pegs    = "equal"                   # equal (r1 = r2 = r) | unequal (r = (r1+r2)/2)
//
//   [[step]]
//   id       = "eq:4"                   # eq:N | def:S:NAME | claim:3.N | conv:S | S:name
//   kind     = "row"                    # row | arms | consequence | definition | claim |
//                                       # convention | approximation
//   latex    = '...'                    # the printed LaTeX
//   printed  = "Fx - f1 + f2 = 0"       # the same in GiNaC syntax ("a = b = c, d = e" allowed)
//   ...kind-specific keys (below)
//
// row:         row = "x" | "z" | "moment"; moment rows name convention = "conv:S"
//              (or "ccw" when the section prints none) and arms = "S:arms".
// arms:        printed = "r_a = 0, r_b = r_d = Sp/2 - r"; row_step = the moment row.
// consequence: rests_on = [ids]; solve_for = [names] (unknowns to take from premises
//              that are not of the form `name = ...`); closed_form = true for a
//              section's final line (numeric cross-check).
// definition:  meaning = "coefficient" (of = "Fz + mu*Fx", other = "Fz - mu*Fx",
//              sign = ±1) | "value" (at = "-1/mu", sign = ±1) | "intercept" | "slope" |
//              "x-crossing" | "abbreviation" | "tie" | "name" (holds by definition:
//              c1 = R1 - r1) | "gap" (site = "left.inner.tip": the exact signed gap of
//              lib's parts.hpp at that site, in x0, l, theta, R1, R2, r1, r2, Sh, Sp);
//              rests_on = [ids];
//              tilt = "-" for the other tilt's line (default "+").
// claim:       claim = "slope-depends" | "constant-slope" | "shrinks" | "cone" |
//              "apex" | "homogeneous"; on = ["2.4:k", …] or sections = [...];
//              apex: section, fans = ["k"], points = [["-1/mu", "alpha"], …];
//              | "least" (states = [consequence ids, each "theta*l = ROOM"]: the first
//              state is the one reached, i.e. has the least room, exactly when the
//              `condition` holds) | "wedging" (section = its contact set: the contacts
//              can wedge exactly when `condition` holds). condition = ["a > b", …] (all
//              hold), domain = ["a > b", …] (the samples drawn), given = "c2 = c1"
//              (a special case). Judged on random samples of the domain; a sample
//              where the two sides differ is a counterexample, reported.
// convention:  moment = "ccw" (↶+) | "cw" (↷+).
// approximation: printed = "NAME = form"; rests_on = [the step defining NAME exactly];
//              variable = "theta"; order = 1: exact − form is O(variable^(order+1))
//              (GiNaC series at variable = 0).
// Any step: unparsed = true when the print cannot be read as it stands; then
// `reading` is the reading that is checked and other_readings are also judged.
// remark = transcription note; text = the printed words (claims).
//
// Every problem is an InputError "FILE:LINE: what was expected".
#pragma once

#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "dualpeg/verify/expr.hpp"
#include "dualpeg/verify/model.hpp"

namespace dualpeg::verify {

// The kind of a step, in the order of Step::Body's alternatives.
enum class Kind { Row, Arms, Consequence, Definition, Claim, Convention, Approximation };
// "row", "arms", … as in the files (kind = "…").
std::string_view kind_name(Kind k);

// The balance a row writes: ΣFx, ΣFz or ΣM (row = "x" | "z" | "moment").
enum class Balance { X, Z, Moment };
std::string_view balance_name(Balance b);

// What a definition's name stands for (meaning = "…"): a quantity of a line
// (coefficient … x-crossing), or a name that stands alone (abbreviation, tie,
// name, gap).
enum class Meaning {
  Coefficient, Value, Intercept, Slope, XCrossing, Abbreviation, Tie, Name, Gap
};
std::string_view meaning_name(Meaning m);

// What a claim asserts (claim = "…").
enum class ClaimKind {
  SlopeDepends, ConstantSlope, Shrinks, Cone, Apex, Homogeneous, Least, Wedging
};

// A moment convention's name as in the files (moment = "…"): "ccw" (↶+) for
// a sign > 0, else "cw" (↷+).
std::string convention_name(int moment_sign);

// Hypotheses of one step alone (given = "g1 = 0, g2 = 0"): a contact state,
// or a claim's special case.
struct Given {
  std::vector<Equation> equations;
  std::string text;
};

// The fields of each kind of step (Step::Row … Step::Approximation).
namespace step_fields {
struct Row {            // row = "x" | "z" | "moment"
  Balance balance = Balance::X;
  std::string convention;  // moment rows: "ccw" or the convention step's id
  std::string arms;        // moment rows: the arms step's id ("" when none)
};
struct Arms {
  std::string row_step;  // the moment row the arms belong to
};
struct Consequence {
  std::vector<GiNaC::symbol> solve_for;
  bool closed_form = false;  // a section's final line (numeric cross-check)
  Given given;
};
struct Definition {
  Meaning meaning = Meaning::Name;
  GiNaC::ex of, other;       // coefficient: M = A·(of) + B·(other)
  GiNaC::ex at;              // value: the line's value at X = at
  int sign = 1;
  bool minus_tilt = false;   // tilt = "-": the mirror tilt's line
  std::string site;          // gap: the site (parts.hpp's name)
};
struct Claim {
  ClaimKind claim = ClaimKind::SlopeDepends;
  std::vector<std::string> on;        // slope-depends, shrinks, cone: "SECTION:NAME"
  std::vector<std::string> sections;  // constant-slope, homogeneous; apex, wedging: one
  std::vector<std::string> fans;      // apex: the parameters of the fans
  std::vector<std::pair<GiNaC::ex, GiNaC::ex>> points;  // apex: the printed apexes
  std::vector<std::string> point_text;
  Given given;                        // least, wedging: a special case
  // least, wedging: a conjunction of strict inequalities, each as an
  // expression that is > 0, and the domain sampled
  std::vector<GiNaC::ex> condition, domain;
  std::vector<std::string> states;  // least: the consequence steps of the states
};
struct Convention {
  int moment_sign = 0;  // +1 ccw, −1 cw
};
struct Approximation {
  GiNaC::symbol variable;
  int order = 1;
};
}  // namespace step_fields

// One step: what every kind has (where it is, what is printed, what it rests
// on) and, in `body`, the fields of its kind only.
struct Step {
  std::string id, section;
  std::string where;                 // "FILE:LINE" of the [[step]]
  std::string latex, printed_text, remark, text;
  bool unparsed = false;
  std::vector<std::string> other_readings;
  std::vector<Equation> printed;     // parsed `printed` (or `reading`)
  std::vector<std::vector<Equation>> others;  // parsed other_readings
  std::vector<std::string> rests_on;

  using Row = step_fields::Row;
  using Arms = step_fields::Arms;
  using Consequence = step_fields::Consequence;
  using Definition = step_fields::Definition;
  using Claim = step_fields::Claim;
  using Convention = step_fields::Convention;
  using Approximation = step_fields::Approximation;
  using Body = std::variant<Row, Arms, Consequence, Definition, Claim, Convention, Approximation>;
  Body body;

  Kind kind() const { return static_cast<Kind>(body.index()); }
  // The kind's fields; the step must be of that kind (std::get).
  template <class K>
  const K& as() const {
    return std::get<K>(body);
  }
};

// "a > b" or "a < b" as the expression that is > 0 (a − b or b − a). Throws InputError.
GiNaC::ex parse_inequality(const std::string& text, const std::string& where);

// What the manifest says about the values of its symbols (paper.hpp:
// `domain = "positive"`, `at_least = "r1 + r2"`): the domain on which a claim's
// sign is proved (judge/claim.cpp). Empty: nothing is assumed, no sign is proved.
struct Domain {
  std::vector<GiNaC::symbol> positive;                       // each > 0
  std::vector<std::pair<GiNaC::symbol, GiNaC::ex>> at_least; // symbol >= bound
};

struct SectionFile {
  std::string path, section, title;
  Pegs pegs = Pegs::Equal;
  // From the manifest (paper.hpp): the section's contact set (tilt "+") and
  // its mirror (tilt "−"); empty for a section without one (findings).
  std::vector<SymbolicContact> contacts, mirrored;
  std::optional<Mode> mode;          // lib's mode for the numeric cross-check, if named
  Domain domain;                     // the manifest's, the same for every file of a folder
  std::vector<Step> steps;
};

// Reads and validates one file (syntax, keys, expressions). Cross-references
// between steps are checked by load_derivations.
SectionFile parse_section_toml(const std::string& text, const std::string& path);
// The section files of a derivation folder with their manifest's contact sets
// (paper.hpp's load_derivation_folder(dir).files): sorted by section, ids
// unique, each reference to an earlier step. Throws InputError.
std::vector<SectionFile> load_derivations(const std::string& dir);
// The same for files already read (sorted by section; references checked);
// their contact sets are what the caller gave them (paper.hpp's
// link_with_paper gives the manifest's).
std::vector<SectionFile> link_derivations(std::vector<SectionFile> files);

}  // namespace dualpeg::verify
