#include "dualpeg/contacts.hpp"

#include <fmt/format.h>

namespace dualpeg {

double side_offset(const Contact& c) {
  const double peg = c.peg == Peg::Left ? -1.0 : 1.0;
  return c.side == Side::Outer ? peg : -peg;
}

double normal_x(const Contact& c) { return -side_offset(c); }

PositionForm x_form(const Contact& c) {
  PositionForm f;
  f.sp = c.peg == Peg::Left ? -0.5 : 0.5;
  (c.peg == Peg::Left ? f.r1 : f.r2) = side_offset(c);
  return f;
}

PositionForm z_form(const Contact& c) {
  PositionForm f;
  f.l = c.level == Level::Mouth ? -1.0 : 0.0;
  return f;
}

std::string describe(const Contact& c) {
  return fmt::format("{} peg, {} side, {}", c.peg == Peg::Left ? "left" : "right",
                     c.side == Side::Outer ? "outer" : "inner",
                     c.level == Level::Tip ? "tip corner (z = 0)" : "at the hole mouth (z = -l)");
}

Contact mirrored(const Contact& c) {
  Contact m = c;
  m.peg = c.peg == Peg::Left ? Peg::Right : Peg::Left;
  return m;
}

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
std::vector<Contact> mode_contacts(Mode m, Tilt t) {
  using enum Peg;
  using enum Side;
  using enum Level;
  std::vector<Contact> cs;
  switch (m) {
    case Mode::OnePoint:
      // §2.1, eq. (1): Fx + f1 = 0, so n1 = +x. The paper writes no moment row:
      // a single contact cannot hold a moment, the pegs rotate until a second
      // contact closes. The site only matters for the (unused) moment row; we
      // take the one the two-point outer contact starts from, left outer mouth.
      cs = {{"f1", Left, Outer, Mouth}};
      break;
    case Mode::TwoPointInner:
      // §2.2, eq. (4)–(6): Fx − f1 + f2, so n1 = −x, n2 = +x. r_a = 0 (f1 has no
      // normal-force arm: at the tip), r_b = Sp/2 − r (inner side): the left
      // peg's inner tip corner against the right wall of its hole. r_c = l,
      // r_d = Sp/2 − r: the right peg's inner side at the mouth. Sp < Sh puts
      // both pegs against the inner walls.
      cs = {{"f1", Left, Inner, Tip}, {"f2", Right, Inner, Mouth}};
      break;
    case Mode::TwoPointOuter:
      // §2.3, eq. (8)–(10): Fx + f1 − f2, so n1 = +x, n2 = −x. r_a = l and
      // r_b = Sp/2 + r: the left peg's outer side at the mouth; f2 has only the
      // friction arm r_c = Sp/2 + r: the right peg's outer tip corner. Sp > Sh.
      cs = {{"f1", Left, Outer, Mouth}, {"f2", Right, Outer, Tip}};
      break;
    case Mode::ThreePointOuter:
      // §2.4, eq. (12)–(14): Fx + f1 − f2 − f3, f3 = k·f2 (f2 ∥ f3). f1: arms
      // r_a = l, r_b = Sp/2 + r, left outer mouth. f2: friction arm only,
      // r_c = Sp/2 − r, n = −x: left peg's inner tip corner. f3: friction arm
      // r_d = Sp/2 + r, n = −x: right peg's outer tip corner. The left peg is
      // in two-point contact in its own hole, the right one touches outside.
      cs = {{"f1", Left, Outer, Mouth},
            {"f2", Left, Inner, Tip},
            {"f3", Right, Outer, Tip, Ratio::K, 1}};
      break;
    case Mode::ThreePointInner:
      // §2.5, eq. (16)–(18): Fx + f1 − f2 + f3, f3 = k·f1 (f1 ∥ f3). f1: arms
      // r_b = l, r_a = Sp/2 + r, left outer mouth. f2: r_c = Sp/2 − r only,
      // n = −x: left inner tip corner. f3: r_e = l, r_d = Sp/2 − r, n = +x: the
      // right peg's inner side at the mouth.
      cs = {{"f1", Left, Outer, Mouth},
            {"f2", Left, Inner, Tip},
            {"f3", Right, Inner, Mouth, Ratio::K, 0}};
      break;
    case Mode::FourPoint:
      // §2.6, eq. (20)–(22): Fx + f1 − f2 + f3 − f4, f3 = k·f1, f4 = q·f2. f1:
      // r_a = l, r_b = Sp/2 + r1, left outer mouth. f2: r_c = Sp/2 − r1, left
      // inner tip. f3: r_e = l, r_d = Sp/2 − r2, right inner mouth. f4:
      // r_f = Sp/2 + r2, right outer tip. Each peg in two-point contact in its
      // own hole, which needs Sp = Sh.
      cs = {{"f1", Left, Outer, Mouth},
            {"f2", Left, Inner, Tip},
            {"f3", Right, Inner, Mouth, Ratio::K, 0},
            {"f4", Right, Outer, Tip, Ratio::Q, 1}};
      break;
  }
  if (t == Tilt::Minus)
    for (auto& c : cs) c = mirrored(c);
  return cs;
}

PlacedContact place(const Contact& c, const Geometry& g) {
  const auto eval = [&g](const PositionForm& f) {
    return f.sp * g.sp + f.r1 * g.r1 + f.r2 * g.r2 + f.l * g.l;
  };
  return {Eigen::Vector2d(eval(x_form(c)), eval(z_form(c))), normal_x(c), c.ratio, c.tied_to};
}

std::vector<PlacedContact> place(std::span<const Contact> cs, const Geometry& g) {
  std::vector<PlacedContact> out;
  out.reserve(cs.size());
  for (const auto& c : cs) out.push_back(place(c, g));
  return out;
}

}  // namespace dualpeg
