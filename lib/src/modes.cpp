// The one table of the paper's contact modes (see modes.hpp).
#include "dualpeg/modes.hpp"

#include <algorithm>
#include <fmt/format.h>

#include "dualpeg/errors.hpp"
#include "dualpeg/parse.hpp"

namespace dualpeg {
namespace {

using enum Peg;
using enum Side;
using enum Level;

// How the contacts follow from the paper (tilt "+", the one drawn).
//
// Reading rule. In each section the x row ΣFx = Fx ± f_i … gives the normal
// direction of every contact (+f_i: n = +x). The moment row, written with the
// arms r_a, r_b, … that the section states, gives its position: a normal force
// with arm l acts at the hole mouth (z = −l), one without a normal-force term
// acts at the tip (z = 0); the friction arm gives |x| = Sp/2 ± r, i.e. the
// outer (+r) or inner (−r) side. A wall pushes the peg away from itself, so
// n = +x means the wall is on the contact's left: the outer side of the left
// peg or the inner side of the right peg. In every mode this reproduces the
// printed moment row term by term with M = z·Fx − x·Fz (↶+), and all modes
// come out with the same tilt: tips shifted to +x against the upper parts.

// §2.1, eq. (1): Fx + f1 = 0, so n1 = +x. The paper writes no moment row: a
// single contact cannot hold a moment, the pegs rotate until a second contact
// closes. The site only matters for the (unused) moment row; we take the one
// the two-point outer contact starts from, left outer mouth.
constexpr Contact kOnePoint[] = {{"f1", Left, Outer, Mouth}};

// §2.2, eq. (4)–(6): Fx − f1 + f2, so n1 = −x, n2 = +x. r_a = 0 (f1 has no
// normal-force arm: at the tip), r_b = Sp/2 − r (inner side): the left peg's
// inner tip corner against the right wall of its hole. r_c = l, r_d = Sp/2 − r:
// the right peg's inner side at the mouth. Sp < Sh puts both pegs against the
// inner walls.
constexpr Contact kTwoPointInner[] = {{"f1", Left, Inner, Tip}, {"f2", Right, Inner, Mouth}};

// §2.3, eq. (8)–(10): Fx + f1 − f2, so n1 = +x, n2 = −x. r_a = l and
// r_b = Sp/2 + r: the left peg's outer side at the mouth; f2 has only the
// friction arm r_c = Sp/2 + r: the right peg's outer tip corner. Sp > Sh.
constexpr Contact kTwoPointOuter[] = {{"f1", Left, Outer, Mouth}, {"f2", Right, Outer, Tip}};

// §2.4, eq. (12)–(14): Fx + f1 − f2 − f3, f3 = k·f2 (f2 ∥ f3). f1: arms
// r_a = l, r_b = Sp/2 + r, left outer mouth. f2: friction arm only,
// r_c = Sp/2 − r, n = −x: left peg's inner tip corner. f3: friction arm
// r_d = Sp/2 + r, n = −x: right peg's outer tip corner. The left peg is in
// two-point contact in its own hole, the right one touches outside.
constexpr Contact kThreePointOuter[] = {{"f1", Left, Outer, Mouth},
                                        {"f2", Left, Inner, Tip},
                                        {"f3", Right, Outer, Tip, Ratio::K, 1}};

// §2.5, eq. (16)–(18): Fx + f1 − f2 + f3, f3 = k·f1 (f1 ∥ f3). f1: arms
// r_b = l, r_a = Sp/2 + r, left outer mouth. f2: r_c = Sp/2 − r only, n = −x:
// left inner tip corner. f3: r_e = l, r_d = Sp/2 − r, n = +x: the right peg's
// inner side at the mouth.
constexpr Contact kThreePointInner[] = {{"f1", Left, Outer, Mouth},
                                        {"f2", Left, Inner, Tip},
                                        {"f3", Right, Inner, Mouth, Ratio::K, 0}};

// §2.6, eq. (20)–(22): Fx + f1 − f2 + f3 − f4, f3 = k·f1, f4 = q·f2. f1:
// r_a = l, r_b = Sp/2 + r1, left outer mouth. f2: r_c = Sp/2 − r1, left inner
// tip. f3: r_e = l, r_d = Sp/2 − r2, right inner mouth. f4: r_f = Sp/2 + r2,
// right outer tip. Each peg in two-point contact in its own hole, which needs
// Sp = Sh.
constexpr Contact kFourPoint[] = {{"f1", Left, Outer, Mouth},
                                  {"f2", Left, Inner, Tip},
                                  {"f3", Right, Inner, Mouth, Ratio::K, 0},
                                  {"f4", Right, Outer, Tip, Ratio::Q, 1}};

constexpr ModeInfo kModes[] = {
    {Mode::OnePoint, "one-point", "One-point", "การสัมผัสหนึ่งจุด", "2.1", 3, "", Spacing::Any,
     PegSizes::Irrelevant, kOnePoint},
    {Mode::TwoPointInner, "two-point-inner", "Two-point inner", "การสัมผัสสองจุดใน", "2.2", 7,
     "Sp < Sh", Spacing::PegsCloser, PegSizes::Equal, kTwoPointInner},
    {Mode::TwoPointOuter, "two-point-outer", "Two-point outer", "การสัมผัสสองจุดนอก", "2.3", 11,
     "Sp > Sh", Spacing::PegsWider, PegSizes::Equal, kTwoPointOuter},
    {Mode::ThreePointOuter, "three-point-outer", "Three-point outer", "การสัมผัสสามจุดนอก", "2.4",
     15, "Sp > Sh", Spacing::PegsWider, PegSizes::Equal, kThreePointOuter},
    {Mode::ThreePointInner, "three-point-inner", "Three-point inner", "การสัมผัสสามจุดใน", "2.5",
     19, "Sp < Sh", Spacing::PegsCloser, PegSizes::Equal, kThreePointInner},
    {Mode::FourPoint, "four-point", "Four-point", "การสัมผัสสี่จุด", "2.6", 23, "Sp = Sh",
     Spacing::Equal, PegSizes::Unequal, kFourPoint},
};

// The table is complete and in enum order: row i describes kAllModes[i].
constexpr bool table_in_order() {
  if (std::size(kModes) != kAllModes.size()) return false;
  for (std::size_t i = 0; i < kAllModes.size(); ++i)
    if (kModes[i].mode != kAllModes[i] || static_cast<std::size_t>(kAllModes[i]) != i ||
        kModes[i].contacts.size() > kMaxModeContacts)
      return false;
  return true;
}
static_assert(table_in_order(), "kModes must have one row per Mode, in enum order, of at most kMaxModeContacts contacts");

bool uses(std::span<const Contact> cs, Ratio r) {
  return std::any_of(cs.begin(), cs.end(), [r](const Contact& c) { return c.ratio == r; });
}

}  // namespace

bool ModeInfo::uses_k() const { return uses(contacts, Ratio::K); }
bool ModeInfo::uses_q() const { return uses(contacts, Ratio::Q); }

const ModeInfo& mode_info(Mode m) { return kModes[static_cast<std::size_t>(m)]; }

std::string_view mode_name(Mode m) { return mode_info(m).name; }
std::string_view mode_section(Mode m) { return mode_info(m).section; }
int mode_equation(Mode m) { return mode_info(m).equation; }
std::string_view mode_title(Mode m) { return mode_info(m).title; }
std::string_view mode_condition(Mode m) { return mode_info(m).condition; }
bool mode_uses_k(Mode m) { return mode_info(m).uses_k(); }
bool mode_uses_q(Mode m) { return mode_info(m).uses_q(); }
bool mode_assumes_equal_pegs(Mode m) { return mode_info(m).pegs == PegSizes::Equal; }

std::string mode_name_list() {
  std::string s;
  for (std::size_t i = 0; i < std::size(kModes); ++i) {
    if (i > 0) s += i + 1 == std::size(kModes) ? " or " : ", ";
    s += kModes[i].name;
  }
  return s;
}

Mode parse_mode(std::string_view name) {
  for (const auto& row : kModes)
    if (row.name == name) return row.mode;
  throw InputError(fmt::format("unknown mode '{}': expected one of {}", echo(name), mode_name_list()));
}

}  // namespace dualpeg
