// dualpeg — the six contact modes of the paper "Jamming Diagram of Dual Pegs",
// every per-mode fact in ONE table.
//
// Each mode has one row (lib/src/modes.cpp): its CLI name, the paper's section,
// heading and closed-form equation number, the spacing condition under which
// the paper says it occurs, what the paper assumes of the peg sizes, and its
// contacts for tilt "+" (the sites, in the paper's numbering f1 … f4, with the
// force ratios k, q that tie them), each with the paper's reasoning beside it
// as a comment. Everything else reads this table: mode_contacts (contacts.hpp)
// mirrors the contacts for tilt "−", check_mode_condition and default_geometry
// (geometry.hpp) read the spacing rule and the peg sizes, paper::printed_line
// (paper.hpp) finds the printed closed form by its equation number, the CLI
// takes names, titles and help texts from here. Adding a mode is: one
// enumerator, one entry in kAllModes, one row in the table (and, if the paper
// prints one, its closed form in paper.cpp under its equation number).
//
// Typical use:
//   const dualpeg::ModeInfo& info = dualpeg::mode_info(Mode::ThreePointOuter);
//   for (const dualpeg::Contact& c : info.contacts) ...;   // tilt "+"
//   if (info.uses_k()) ...;
//   Mode m = dualpeg::parse_mode("two-point-inner");        // throws InputError
#pragma once

#include <array>
#include <span>
#include <string>
#include <string_view>

#include "dualpeg/sites.hpp"

namespace dualpeg {

// The six contact modes of the paper, in the order of its sections 2.1–2.6.
enum class Mode {
  OnePoint,         // §2.1 การสัมผัสหนึ่งจุด
  TwoPointInner,    // §2.2 การสัมผัสสองจุดใน
  TwoPointOuter,    // §2.3 การสัมผัสสองจุดนอก
  ThreePointOuter,  // §2.4 การสัมผัสสามจุดนอก
  ThreePointInner,  // §2.5 การสัมผัสสามจุดใน
  FourPoint,        // §2.6 การสัมผัสสี่จุด
};
inline constexpr std::array<Mode, 6> kAllModes = {
    Mode::OnePoint,        Mode::TwoPointInner,   Mode::TwoPointOuter,
    Mode::ThreePointOuter, Mode::ThreePointInner, Mode::FourPoint};

// The paper's condition on the centre distances for a mode to occur.
enum class Spacing {
  Any,             // no condition (one-point)
  PegsCloser,      // Sp < Sh: the pegs lean on the inner walls (inner modes)
  PegsWider,       // Sp > Sh: the pegs lean on the outer walls (outer modes)
  Equal,           // Sp = Sh (four-point)
};

// What the paper's section assumes of the two peg radii.
enum class PegSizes {
  Irrelevant,      // the printed line does not involve them (one-point, eq. 3)
  Equal,           // r1 = r2 = r, d = 2r (sections 2.2–2.5)
  Unequal,         // r1 and r2 kept apart (section 2.6)
};

// Every fact about one mode. A row of the table in lib/src/modes.cpp.
inline constexpr std::size_t kMaxModeContacts = 4;

struct ModeInfo {
  Mode mode;
  std::string_view name;        // CLI name: "two-point-inner"
  std::string_view title;       // for plots and headings: "Two-point inner"
  std::string_view thai;        // the paper's heading: "การสัมผัสสองจุดใน"
  std::string_view section;     // the paper's section: "2.2"
  int equation;                 // number of its printed closed form: 7 (paper.hpp)
  std::string_view condition;   // the spacing condition as text: "Sp < Sh", "" if none
  Spacing spacing;              // the same condition, as a rule
  PegSizes pegs;                // what the paper assumes of r1, r2
  // The contacts for tilt "+" in the paper's numbering; tilt "−" is the mirror
  // image (contacts.hpp: mode_contacts). Contacts tied by a ratio carry it.
  // At most kMaxModeContacts (the four-point mode's).
  std::span<const Contact> contacts;

  // Whether the mode's line depends on k / on q: some contact is tied by it.
  bool uses_k() const;
  bool uses_q() const;
};

// The row of a mode.
const ModeInfo& mode_info(Mode m);

// Thin readers of the table (kept for the code that uses them).
// "one-point", "two-point-inner", ... (the CLI's MODE names).
std::string_view mode_name(Mode m);
// Inverse of mode_name; throws InputError listing the valid names.
Mode parse_mode(std::string_view name);
// "one-point, two-point-inner, … or four-point": the valid names, for help texts.
std::string mode_name_list();
// The paper's section of the mode, "2.1" … "2.6".
std::string_view mode_section(Mode m);
// Number of the paper's closed-form equation for the mode: 3, 7, 11, 15, 19, 23.
int mode_equation(Mode m);
// "Two-point inner" etc.
std::string_view mode_title(Mode m);
// Whether the mode's line depends on k (three- and four-point) and on q (four-point).
bool mode_uses_k(Mode m);
bool mode_uses_q(Mode m);
// The paper's condition for the mode to occur, as text: "Sp < Sh" (inner
// modes), "Sp > Sh" (outer modes), "Sp = Sh" (four-point), "" (one-point).
std::string_view mode_condition(Mode m);
// Whether the paper's closed form for the mode assumes equal pegs (§2.2–2.5).
bool mode_assumes_equal_pegs(Mode m);

}  // namespace dualpeg
