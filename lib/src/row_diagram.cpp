#include "dualpeg/row_diagram.hpp"

#include <fmt/format.h>

#include "dualpeg/contacts.hpp"
#include "dualpeg/errors.hpp"

namespace dualpeg {
namespace {

// The contacts of a tilt's line, in the equilibrium system's order: a paper
// mode's numbered and tied contacts (contacts.hpp: mode_contacts, the sites
// mapped by row_site), or the sites untied in index order.
std::vector<PlacedContact> line_contacts(const Row& row, double l, RowSiteSet sites, Tilt tilt,
                                         std::optional<Mode> mode) {
  std::vector<PlacedContact> out;
  if (mode) {
    for (const Contact& c : mode_contacts(*mode, tilt)) {
      PlacedContact p = place(row, l, row_site(site_of(c)));
      p.ratio = c.ratio, p.tied_to = c.tied_to;
      out.push_back(p);
    }
    return out;
  }
  for (int i = 0; i < kMaxRowSites; ++i)
    if ((sites.bits >> i) & 1u) out.push_back(place(row, l, row_site_at(i)));
  return out;
}

}  // namespace

PlacedContact place(const Row& row, double l, RowSite s) {
  const RowPeg& peg = row.pegs[static_cast<std::size_t>(s.peg)];
  const bool left = s.flank == Flank::Left;
  return {Eigen::Vector2d(left ? peg.x - peg.r : peg.x + peg.r, s.level == Level::Mouth ? -l : 0.0),
          left ? 1.0 : -1.0};
}

RowSite mirrored(RowSite s, int pegs) {
  return {pegs - 1 - s.peg, s.flank == Flank::Left ? Flank::Right : Flank::Left, s.level};
}

RowSiteSet mirrored(RowSiteSet set, int pegs) {
  RowSiteSet out;
  for (int i = 0; i < kMaxRowSites; ++i)
    if ((set.bits >> i) & 1u) out.insert(mirrored(row_site_at(i), pegs));
  return out;
}

double moment_radius(const Row& row) {
  double sum = 0;
  for (const RowPeg& p : row.pegs) sum += p.r;
  return sum / row.size();
}

RowStateDiagram row_state_diagram(const Row& row, Friction f, double l, const RowState& st,
                                  ForceRatios kq) {
  validate(row);
  validate(f);
  if (!std::isfinite(l) || !(l > 0)) throw InputError(fmt::format("depth must be > 0 (got {})", l));
  validate(kq);
  const int n = row.size();
  const std::string name = fmt::format("at depth {}, tilt {}: {}", l, tilt_sign(st.tilt), state_name(st, n));
  if (st.limit != TiltLimit::Contact || st.active.empty())
    throw InputError(fmt::format("{}: no contact state, so no jamming diagram", name));
  if (!st.mode && st.active.size() > 2)
    throw InputError(fmt::format(
        "{}: {} contacts that are not one of the paper's modes: no force ratio ties their normal "
        "forces, so their equilibria fill a region, not a line (whether they wedge: `dualpeg wedge "
        "--parts`)",
        name, st.active.size()));
  RowStateDiagram d;
  d.mode = st.mode;
  d.r = moment_radius(row);
  const RowSiteSet other = mirrored(st.active, n);
  d.sites_plus = st.tilt == Tilt::Plus ? st.active : other;
  d.sites_minus = st.tilt == Tilt::Plus ? other : st.active;
  const auto line = [&](RowSiteSet sites, Tilt t) {
    const auto placed = line_contacts(row, l, sites, t, st.mode);
    try {
      return EquilibriumSystem(placed, f.mu, kq).sliding_line(d.r);
    } catch (const InputError& e) {
      throw InputError(fmt::format("{}: tilt {}'s line of {}: {}", name, tilt_sign(t), site_names(sites),
                                   e.what()));
    }
  };
  d.plus = line(d.sites_plus, Tilt::Plus);
  d.minus = line(d.sites_minus, Tilt::Minus);
  const SlidingLine lines[] = {d.plus, d.minus};
  d.region = region_of_lines(lines, 1.0 / f.mu);
  return d;
}

}  // namespace dualpeg
