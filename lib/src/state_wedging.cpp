#include "dualpeg/state_wedging.hpp"

#include <cmath>
#include <fmt/format.h>

#include "dualpeg/cancel.hpp"
#include "dualpeg/errors.hpp"

namespace dualpeg {

std::vector<FrictionContact> site_contacts(const Parts& g, const Holes& h, Friction f, const Pose& pose,
                                           SiteSet sites) {
  std::vector<FrictionContact> out;
  for (Site s : kAllSites)
    if (sites.contains(s)) {
      const SiteState st = site_state(g, h, pose, s);
      out.push_back({std::string(site_name(s)), st.p_OC, st.n, f.mu});
    }
  return out;
}

StateWedging state_wedging(const Parts& g, const Holes& h, Friction f, const Pose& pose, SiteSet sites,
                           bool witness) {
  StateWedging w;
  if (sites.size() < 2) {
    w.result.possible = false;
    w.result.reason = sites.empty() ? "no contact" : "a single contact cannot wedge";
    return w;
  }
  if (!witness && sites.size() == 2) {
    // The closed form, without keeping the contacts (the sweep's hot path).
    std::array<FrictionContact, 2> pair;
    std::size_t k = 0;
    for (Site s : kAllSites)
      if (sites.contains(s)) {
        const SiteState st = site_state(g, h, pose, s);
        pair[k].p = st.p_OC, pair[k].n = st.n, pair[k].mu = f.mu;
        ++k;
      }
    w.result.possible = two_contact_wedging(pair[0], pair[1]);
    return w;
  }
  w.contacts = site_contacts(g, h, f, pose, sites);
  w.result = wedging_test(w.contacts);
  return w;
}

FormingState forming_state(const Parts& g, const Holes& h, Friction f, double theta) {
  FormingState fs;
  fs.depth = forming_depth(g, h, theta);
  const Tilt tilt = theta >= 0 ? Tilt::Plus : Tilt::Minus;
  if (!fs.depth.exists) {
    fs.state = name_state({}, tilt);
    fs.wedging.result.reason = fs.depth.reason;
    return fs;
  }
  fs.state = name_state(fs.depth.active, tilt);
  fs.wedging = state_wedging(g, h, f, {fs.depth.x0, fs.depth.l, theta}, fs.depth.active);
  return fs;
}

namespace {

struct Pair {
  Site a, b;
};

// The two-point states of tilt "+" (docs/states-closed-forms.md, eqs. 5–8);
// tilt "−" uses the mirrored sites.
constexpr std::array<Pair, 4> kPlusPairs = {{
    {{Peg::Left, Side::Inner, Level::Tip}, {Peg::Right, Side::Inner, Level::Mouth}},  // inner
    {{Peg::Left, Side::Outer, Level::Mouth}, {Peg::Right, Side::Outer, Level::Tip}},  // outer
    {{Peg::Left, Side::Inner, Level::Tip}, {Peg::Left, Side::Outer, Level::Mouth}},   // own, left
    {{Peg::Right, Side::Outer, Level::Tip}, {Peg::Right, Side::Inner, Level::Mouth}}, // own, right
}};

// The depth at which the pair alone closes at tilt θ, and the offset there:
// the pair's two bounds A + B·l meet (B = tan θ for a mouth site).
struct PairClosure {
  bool closes = false;
  double l = 0, x0 = 0;
};
PairClosure close_pair(const Parts& g, const Holes& h, const Pair& p, double theta) {
  const auto b = offset_bounds(g, h, 0.0, theta);
  const auto& ba = b[static_cast<std::size_t>(index(p.a))];
  const auto& bb = b[static_cast<std::size_t>(index(p.b))];
  if (ba.lower == bb.lower) return {};
  const Site up = ba.lower ? p.b : p.a, lo = ba.lower ? p.a : p.b;
  const auto& bu = ba.lower ? bb : ba;
  const auto& bl = ba.lower ? ba : bb;
  const double t = std::tan(theta);
  const double rate = (up.level == Level::Mouth ? t : 0.0) - (lo.level == Level::Mouth ? t : 0.0);
  if (!(rate < 0)) return {};
  PairClosure c;
  c.l = (bu.x0_bound - bl.x0_bound) / -rate;
  c.closes = c.l > 0;
  c.x0 = bu.x0_bound + (up.level == Level::Mouth ? t * c.l : 0.0);
  return c;
}

}  // namespace

std::vector<TwoPointOnset> wedging_onsets(const Parts& g, const Holes& h, Friction f, Tilt tilt) {
  validate(g, h);
  const double sign = tilt == Tilt::Plus ? 1.0 : -1.0;
  std::vector<TwoPointOnset> out;
  for (Pair p : kPlusPairs) {
    if (tilt == Tilt::Minus) p = {mirrored(p.a), mirrored(p.b)};
    TwoPointOnset o;
    o.pair.insert(p.a);
    o.pair.insert(p.b);
    o.name = name_state(o.pair, tilt).name;
    // Small angle: the room G is the pair's bound difference at θ = 0, the
    // spread the horizontal distance of the two sides (eq. 11: θ_w = G/(μ·Δx)).
    const auto b0 = offset_bounds(g, h, 1.0, 0.0);
    const auto& ba = b0[static_cast<std::size_t>(index(p.a))];
    const auto& bb = b0[static_cast<std::size_t>(index(p.b))];
    o.room = std::abs(ba.x0_bound - bb.x0_bound);
    o.spread = std::abs(site_state(g, h, {0, 1, 0}, p.a).p_OC.x() -
                        site_state(g, h, {0, 1, 0}, p.b).p_OC.x());
    o.theta_small_angle = sign * o.room / (f.mu * o.spread);
    // Exact: wedges(θ) is false at small |θ| (the pair closes deep, l > μ·Δx)
    // and true once the closing depth is shallow enough; bisect on |θ|.
    const auto wedges = [&](double a, PairClosure* at) {
      const PairClosure c = close_pair(g, h, p, sign * a);
      if (at) *at = c;
      if (!c.closes) return false;
      if (a >= tilt_limit_in_hole(g, c.l, tilt)) return false;  // a peg has left its hole
      const auto cs = site_contacts(g, h, f, {c.x0, c.l, sign * a}, o.pair);
      return two_contact_wedging(cs[0], cs[1]);
    };
    // Scan up from well below the small-angle value in steps of 2% (the
    // window can be closed above by a peg leaving its hole), then bisect.
    double lo = std::abs(o.theta_small_angle) / 64, hi = lo;
    while (wedges(lo, nullptr) && lo > 1e-300) lo /= 2;
    hi = lo;
    while (!wedges(hi, nullptr) && hi < 1.4) lo = hi, hi *= 1.02;
    if (wedges(hi, nullptr)) {
      for (int it = 0; it < 200 && hi - lo > 4e-16 * hi; ++it) {
        const double mid = 0.5 * (lo + hi);
        (wedges(mid, nullptr) ? hi : lo) = mid;
      }
      PairClosure c;
      wedges(hi, &c);
      o.found = true;
      o.theta_exact = sign * hi;
      o.depth_at_onset = c.l;
      const FormingDepth fd = forming_depth(g, h, sign * hi);
      o.forms_first = fd.exists && fd.active == o.pair;
    }
    out.push_back(o);
  }
  return out;
}

DepthStates states_at_depth(const Parts& g, const Holes& h, Friction f, double l, bool witness) {
  const Geometry at{g, f, l};  // the paper's case at this depth, for the states' lines
  DepthStates d;
  d.depth = l;
  for (Tilt t : {Tilt::Plus, Tilt::Minus}) {
    TiltState& r = d.tilts[t == Tilt::Plus ? 0 : 1];
    r.largest = largest_tilt(g, h, l, t);
    r.state = name_state(r.largest.active, t, r.largest.limit);
    r.line = state_line(r.state, at);
    r.wedging =
        state_wedging(g, h, f, {r.largest.x0, l, r.largest.theta}, r.largest.active, witness);
  }
  return d;
}

void sweep_depths(const Parts& g, const Holes& h, Friction f, double lo, double hi, int samples,
                  const std::function<void(const DepthStates&)>& each) {
  if (!(samples >= 2)) throw InputError(fmt::format("samples must be >= 2 (got {})", samples));
  for (int i = 0; i < samples; ++i) {
    poll_cancel();
    each(states_at_depth(g, h, f, lo + (hi - lo) * i / (samples - 1), false));
  }
}

std::vector<DepthStates> sweep_depths(const Parts& g, const Holes& h, Friction f, double lo, double hi,
                                      int samples) {
  std::vector<DepthStates> out;
  if (samples >= 2) out.reserve(static_cast<std::size_t>(samples));
  sweep_depths(g, h, f, lo, hi, samples, [&](const DepthStates& d) { out.push_back(d); });
  return out;
}

}  // namespace dualpeg
