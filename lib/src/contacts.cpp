#include "dualpeg/contacts.hpp"

#include "dualpeg/parts.hpp"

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

// One table of site names: parts.cpp's, behind site_name(Site).
std::string site_name(const Contact& c) { return std::string(site_name(site_of(c))); }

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

std::vector<Contact> mode_contacts(Mode m, Tilt t) {
  const auto& plus = mode_info(m).contacts;
  std::vector<Contact> cs(plus.begin(), plus.end());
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
