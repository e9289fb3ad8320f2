// The quasi-static insertion of insertion.hpp: the continuation over the depth
// steps. Stage 1 (insertion_stage1.hpp) names the active set, stage 2
// (insertion_equilibrium.hpp) solves the exact frictional equilibrium on it,
// every step is checked, and a step with no sliding equilibrium is judged
// jammed or wedged.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "dualpeg/cancel.hpp"
#include "dualpeg/contacts.hpp"
#include "dualpeg/errors.hpp"
#include "dualpeg/insertion.hpp"
#include "dualpeg/parse.hpp"
#include "dualpeg/parts.hpp"
#include "dualpeg/row_diagram.hpp"
#include "dualpeg/wedging.hpp"
#include "insertion_equilibrium.hpp"
#include "scales.hpp"
#include "insertion_stage1.hpp"

namespace dualpeg {
namespace {

using namespace insertion;

// The names of a set of the model's sites: the pair's (sorted, parts.hpp) or a row's (index order).
std::string names_of(const Model& m, SiteBits set) {
  if (m.pair) return site_names(SiteSet{static_cast<std::uint8_t>(set.bits)});
  RowSiteSet out;
  for (std::size_t i = 0; i < m.n; ++i)
    if (set.contains(i)) out.insert(m.sites[i]);
  return site_names(out);
}

// ---------------------------------------------------------------------------
// The step outcome.
struct StepResult {
  bool sliding = false;
  Solution sol;     // sliding: the checked equilibrium; not sliding: the stuck pose
  SiteBits touching; // not sliding: the contacts that hold
  bool stage1 = false;
  bool ipopt = false;
};

// A solved pose moved down with the support to z_S (l shifted rigidly: a
// step's first guess), on its natural branches there.
Solution moved_down(const Model& m, const Solution& s, double z_s) {
  Solution out = s;
  out.q[2] += z_s - m.support_point(s.q).y();
  out.kinds = m.kinds_at(out.q);
  return out;
}

// The continuation without Ipopt: the free pose while nothing touches, else
// the previous active set and (when it no longer holds) the primal search
// from it. When that does not end on a checked equilibrium the step is
// halved (at most `halvings` times, the intermediate poses not recorded);
// nullopt sends the step to Ipopt.
std::optional<Solution> continue_without_ipopt(const Model& m, double z_s, const Solution& prev,
                                               InsertionStats& stats, int halvings) {
  if (prev.active.empty()) {
    Solution free;
    free.q = m.rest(z_s);
    free.kinds = m.kinds_at(free.q);
    bool clear = true;
    for (std::size_t i = 0; i < m.n; ++i)
      clear = clear && m.site(free.q, i, free.kinds[i]).gap >= m.gap_floor;
    if (clear) return free;
  }
  const double z_prev = m.support_point(prev.q).y();
  const Solution guess = moved_down(m, prev, z_s);
  VisitedSets visited;
  const ActiveSetSearch search = search_active_set(m, prev.active, guess, z_s, visited, stats.newton_solves);
  if (search.last == Check::Ok) {
    if (visited.size > 1) ++stats.searched_steps;
    return search.sol;
  }
  if (halvings == 0) return std::nullopt;
  const auto mid = continue_without_ipopt(m, 0.5 * (z_prev + z_s), prev, stats, halvings - 1);
  if (!mid) return std::nullopt;
  ++stats.halved_steps;
  return continue_without_ipopt(m, z_s, *mid, stats, halvings - 1);
}

// Stage 1 from the previous step moved down with the support. It measures
// each gap on the branch of its start pose; when its answer lies on other
// branches (a corner passed a chamfer's lower edge within the step), it is
// solved again from that answer on the answer's branches. The answer as a
// guess for stage 2, with the sites it names (touching and loaded) and those
// it leaves within 1e-4 of touching (`near`).
struct Stage1Guess {
  Solution guess;
  SiteBits named, near;
};
Stage1Guess stage1_guess(const Model& m, double z_s, const Solution& prev, StageOne& stage1, bool ipopt) {
  const Solution start = moved_down(m, prev, z_s);
  Kinds kinds = start.kinds;
  Eigen::Vector3d from = start.q;
  for (int round = 0; round < 4; ++round) {
    if (!stage1.solve(kinds, z_s, from, prev))
      throw SolverError(fmt::format("{} did not converge at depth {:.6g}{}",
                                    ipopt ? "Ipopt" : "the active-set step solver", start.q[2],
                                    stage1.failure.empty() ? "" : fmt::format(" ({})", stage1.failure)));
    const Kinds now = m.kinds_at(stage1.q);
    if (now == kinds) break;
    kinds = now;
    from = stage1.q;
  }
  Stage1Guess out;
  Solution& guess = out.guess;
  guess = start;
  guess.q = stage1.q;
  guess.deflection = m.deflection_of(stage1.q);
  guess.kinds = m.kinds_at(stage1.q);
  for (std::size_t i = 0; i < m.n; ++i) {
    const double gap = m.site(stage1.q, i, guess.kinds[i]).gap;
    if (gap <= 1e-6 * m.length_scale && stage1.normal[i] > 1e-9 * m.force_scale)
      out.named.insert(i);
    if (gap <= 1e-4 * m.length_scale) out.near.insert(i);
    guess.normal[i] = std::max(stage1.normal[i], prev.normal[i]);
  }
  guess.fz = std::max(prev.fz, 0.0);
  return out;
}

// No sliding equilibrium: the pose the touching contacts fix (where the pegs
// stick), from the searches' pulling set or else the guess projected onto
// the touching sites; a mouth site whose edge B is below the peg's tip there
// (Open: its gap is +∞) touches nothing and is left out.
StepResult stuck_step(const Model& m, double z_s, const Solution& guess, SiteBits touching,
                      const std::optional<Solution>& pulling) {
  StepResult res;
  if (touching.empty())
    throw SolverError(fmt::format(
        "no checked equilibrium at depth {:.6g}: Ipopt's pose touches nothing but the free pose "
        "penetrates", guess.q[2]));
  if (pulling) {
    res.sol = *pulling;
  } else {
    res.sol = guess;
    res.sol.q = project_onto_contacts(m, touching, guess.kinds, z_s, guess.q);
    if (!res.sol.q.allFinite())
      throw SolverError(fmt::format(
          "no checked equilibrium at depth {:.6g}: the stuck pose on {} could not be found",
          guess.q[2], names_of(m, touching)));
    res.sol.deflection = m.deflection_of(res.sol.q);
  }
  // Every site that touches at the stuck pose (gap within 1e-9·L), not only
  // those stage 1 loads: with more touching sites than the pose's two
  // freedoms the multipliers are not unique, and each minimiser loads a
  // different subset (the cross-check, benchmarks/results/insertion.md).
  const Kinds at_stuck = m.kinds_at(res.sol.q);
  bool penetrates = false;  // a site within the floor's round-off: the pose is put on every touching site
  for (std::size_t i = 0; i < m.n; ++i) {
    const double gap = at_stuck[i] == ChamferKind::Open ? 1.0 : m.site(res.sol.q, i, at_stuck[i]).gap;
    if (at_stuck[i] == ChamferKind::Open) touching.erase(i);
    else if (gap <= 1e-9 * m.length_scale) touching.insert(i);
    penetrates = penetrates || gap < 0;
  }
  if (penetrates) {
    const Eigen::Vector3d q = project_onto_contacts(m, touching, at_stuck, z_s, res.sol.q);
    if (q.allFinite()) {
      res.sol.q = q;
      res.sol.deflection = m.deflection_of(q);
    }
  }
  if (touching.empty())
    throw SolverError(fmt::format("no checked equilibrium at depth {:.6g}: the stuck pose touches nothing",
                                  res.sol.q[2]));
  res.touching = touching;
  res.sol.active = touching;
  return res;
}

// A stuck step at a located onset of a jam or wedge. The pegs stop where
// their sliding branch ends, so the stuck pose is the near side's, touching
// its contacts and every site within 1e-9·L of touching there: the contact
// whose closing ends the branch among them. It is recorded at the near
// side's depth (the onset, to the location tolerance), so that pose and
// support agree and no gap is forced shut by a projection. Stage 1's pose
// past the onset is a minimiser's choice (each solver put it elsewhere and
// saw other contacts touch: the cross-check, benchmarks/results/insertion.md),
// not the pegs'.
StepResult stuck_at_onset(const Model& m, const Solution& near) {
  StepResult res;
  res.sliding = false;
  res.sol = near;
  res.sol.kinds = m.kinds_at(near.q);
  SiteBits touching = near.active;
  for (std::size_t i = 0; i < m.n; ++i)
    if (res.sol.kinds[i] != ChamferKind::Open &&
        m.site(near.q, i, res.sol.kinds[i]).gap <= 1e-9 * m.length_scale)
      touching.insert(i);
  res.touching = touching;
  res.sol.active = touching;
  return res;
}

// From stage 1's guess: the primal active-set search from its set, then
// every subset of the near sites by how much it differs from that set; the
// first consistent set slides, else the step is stuck.
StepResult settle_stage1(const Model& m, double z_s, Stage1Guess g, InsertionStats& stats) {
  StepResult res;
  VisitedSets visited;
  const ActiveSetSearch search = search_active_set(m, g.named, g.guess, z_s, visited, stats.newton_solves);
  if (search.last == Check::Ok) {
    res.sliding = true;
    res.sol = search.sol;
    return res;
  }
  g.near.bits |= search.added.bits;
  std::optional<Solution> pulling;
  if (search.last == Check::Pulling) {
    pulling = search.sol;
    g.named = search.set;
  }
  const SubsetSearch sub = search_subsets(m, g.near, g.named, g.guess, z_s, visited, stats.newton_solves);
  if (sub.found) {
    res.sliding = true;
    res.sol = *sub.found;
    return res;
  }
  if (!pulling && sub.pulling) {
    pulling = sub.pulling;
    g.named = sub.pulling->active;
  }
  return stuck_step(m, z_s, g.guess, g.named.empty() ? g.near : g.named, pulling);
}

StepResult solve_step(const Model& m, double z_s, const Solution& prev, StageOne& stage1,
                      const InsertionOptions& opt, InsertionStats& stats) {
  StepResult res;
  if (!opt.always_stage1) {
    if (auto sol = continue_without_ipopt(m, z_s, prev, stats, 3)) {
      res.sliding = true;
      res.sol = *sol;
      return res;
    }
  }
  const bool ipopt = opt.solver == StepSolver::Ipopt;
  res = settle_stage1(m, z_s, stage1_guess(m, z_s, prev, stage1, ipopt), stats);
  res.stage1 = true;
  res.ipopt = ipopt;
  return res;
}

// The naming of a run's steps (insertion.hpp: PairSites, RowSites): a site of
// the list, a set, the state of a set at a tilt and its words, and the margin
// of a step's diagram point to its state's slide region.
template <class Sites>
struct Naming;

template <>
struct Naming<PairSites> {
  // The pair's list is kAllSites: place i is index(site), a SiteBits a SiteSet.
  static Site site(const Model&, std::size_t i) { return kAllSites[i]; }
  static SiteSet set(const Model&, SiteBits b) { return SiteSet{static_cast<std::uint8_t>(b.bits)}; }
  static State state(const Model&, SiteSet active, Tilt tilt) { return name_state(active, tilt); }
  static std::string state_words(const Model&, const State& st) { return st.name; }
  // The signed margin of the point p to the state's slide region: the paper
  // mode's (both tilts' lines), the one line of a two-site state's, the
  // one-point strip's; none for other states.
  static std::optional<double> margin(const Model& m, const InsertionStep& s, const Eigen::Vector2d& p) {
    const Geometry g = diagram_geometry(*m.pair, s.pose.l);
    const double x_limit = 1.0 / g.friction.mu;
    const auto mode_margin = [&](Mode mode, ForceRatios kq) {
      const SlidingLine lines[] = {mode_line(mode, Tilt::Plus, g, kq), mode_line(mode, Tilt::Minus, g, kq)};
      return signed_margin(lines, x_limit, p);
    };
    try {
      if (s.state.mode) return mode_margin(*s.state.mode, s.ratios);
      if (const auto line = state_line(s.state, g)) {
        const SlidingLine lines[] = {*line};
        return signed_margin(lines, x_limit, p);
      }
      if (s.active.size() == 1) return mode_margin(Mode::OnePoint, {});
    } catch (const InputError&) {
    }
    return std::nullopt;
  }
};

template <>
struct Naming<RowSites> {
  static RowSite site(const Model& m, std::size_t i) { return m.sites[i]; }
  static RowSiteSet set(const Model& m, SiteBits b) {
    RowSiteSet out;
    for (std::size_t i = 0; i < m.n; ++i)
      if (b.contains(i)) out.insert(m.sites[i]);
    return out;
  }
  // row.hpp's state of the touching sites (a paper mode for two pegs, as state_reached).
  static RowState state(const Model& m, RowSiteSet active, Tilt tilt) {
    RowState st;
    st.active = active;
    st.tilt = tilt;
    if (m.p.row.size() == 2) st.mode = paper_mode(pair_sites(active), tilt);
    return st;
  }
  static std::string state_words(const Model& m, const RowState& st) { return state_name(st, m.p.row.size()); }
  // The signed margin of p to row_diagram.hpp's region of the state (its
  // lines for both tilts), at the lever below the deepest chamfer; none where
  // the state has no line.
  static std::optional<double> margin(const Model& m, const RowInsertionStep& s, const Eigen::Vector2d& p) {
    try {
      return signed_margin(
          row_state_diagram(m.p.row, m.p.friction, diagram_depth(m.p.row, s.pose.l), s.state, s.ratios).region, p);
    } catch (const InputError&) {
    }
    return std::nullopt;
  }
};

template <class Step>
std::string step_label(const Step& s, const std::string& state_words) {
  if (s.active.empty()) return "free";
  if (s.on_chamfer) return "chamfer crossing";
  if (s.state.mode) return std::string(mode_name(*s.state.mode));
  return state_words;
}

// The compliance's scales, by geometry.cpp's rule (ratios within 1e-12 to
// 1e12, the range double precision resolves): the angular stiffness against
// the lateral one over the pegs' size, Kθ/(Kx·r²), and Lc/r. Beyond, the
// balance of the two springs is lost to round-off (Kx = 1e20 against
// Kθ = 1e4 gave a spring force of 1e304).
void validate_scales(const Compliance& c, double r) {
  const double ratio = c.ktheta / (c.kx * r * r);
  const auto refuse = [](std::string_view what, double v, std::string_view bound) {
    refuse_scale("compliance", "the balance", what, v, bound);
  };
  constexpr double kLo = kScaleLo, kHi = kScaleHi;
  if (!(ratio >= kLo && ratio <= kHi)) refuse("KTHETA/(KX*r^2)", ratio, "allowed 1e-12 to 1e12");
  if (!(c.lc / r <= kHi)) refuse("LC/r", c.lc / r, "allowed up to 1e12");
}

// The depth at which the tilted tips are all below sharp mouth edges: sin|θ0|
// times the farthest tip corner's reach from P's origin.
double sharp_edge_depth(const InsertionProblem& p) {
  return std::sin(std::abs(p.error.theta0)) * (p.parts.sp / 2 + std::max(p.parts.r1, p.parts.r2));
}
double sharp_edge_depth(const RowInsertionProblem& p) {
  double reach = 0;
  for (const RowPeg& peg : p.row.pegs) reach = std::max(reach, std::abs(peg.x) + peg.r);
  return std::sin(std::abs(p.error.theta0)) * reach;
}

// The tilt sign that names a step's state. Upright to round-off (a zero-width
// fit pinches the pegs at θ = 0 with four sites touching), the loaded sites
// are those that resist the wrist turning the pegs toward θ0: that sign, not
// the sign of θ's round-off (which made the label flicker from step to step).
constexpr double kUpright = 1e-12;  // rad
Tilt tilt_of(const SupportError& e, double theta) {
  if (std::abs(theta) <= kUpright) return e.theta0 >= 0 ? Tilt::Plus : Tilt::Minus;
  return theta >= 0 ? Tilt::Plus : Tilt::Minus;
}

// A step whose reduced Hessian (relative to the springs) is above −1e-9 is
// stable: 0 to round-off is a fold of the branch, not a maximum.
constexpr double kFoldTolerance = 1e-9;

// The last state named and its words: consecutive steps keep their touching
// sites for hundreds of steps, and naming them formats strings.
template <class Sites>
struct NamedState {
  bool valid = false;
  std::uint32_t active = 0;
  Tilt tilt = Tilt::Plus;
  typename Sites::State state;
  std::string words;
};

// A step's record from its solution: pose, active sites with their forces
// (and slips since the last record, when one), the support wrench (stuck:
// F_z NaN, insertion.hpp), the balance residual, the stability at `prev`'s
// frozen friction (the pose solved before) and the least gap; the state's
// name from `named` while it stays.
template <class Sites>
BasicInsertionStep<Sites> record_step(const Model& m, const StepResult& sr, const Solution& prev,
                                      const BasicInsertionStep<Sites>* last, InsertionStats& stats,
                                      NamedState<Sites>& named) {
  using Name = Naming<Sites>;
  BasicInsertionStep<Sites> st;
  st.stage1 = sr.stage1;
  st.ipopt = sr.ipopt;
  st.sliding = sr.sliding;
  st.pose = m.pose(sr.sol.q);
  const SiteBits active = sr.sliding ? sr.sol.active : sr.touching;
  st.active = Name::set(m, active);
  const Tilt tilt = tilt_of(m.p.error, st.pose.theta);
  if (!(named.valid && named.active == active.bits && named.tilt == tilt)) {
    typename Sites::State state = Name::state(m, st.active, tilt);
    std::string words = Name::state_words(m, state);
    named = {true, active.bits, tilt, std::move(state), std::move(words)};
  }
  st.state = named.state;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double magnitude = 0;
  const double r = m.moment_radius;
  const auto scaled = [r](const Eigen::Vector3d& w) { return Eigen::Vector3d(w[0], w[1], w[2] / r); };
  const Kinds kinds = m.kinds_at(sr.sol.q);
  st.forces.reserve(static_cast<std::size_t>(active.size()));
  for (std::size_t i = 0; i < m.n; ++i) {
    if (!active.contains(i)) continue;
    const SiteState ss = m.site(sr.sol.q, i, kinds[i]);
    if (kinds[i] == ChamferKind::ChamferFace) st.on_chamfer = true;
    BasicSiteForce<Sites> f;
    f.site = Name::site(m, i);
    f.kind = kinds[i];
    f.p_H = ss.p_H;
    f.n_H = m.normal(sr.sol.q, ss);
    f.t_H = friction_direction(f.n_H);
    if (sr.sliding) {
      f.normal = sr.sol.normal[i];
      f.tangential = m.p.friction.mu * f.normal;
      const Eigen::Vector3d w = contact_wrench(sr.sol.q, f.p_H, f.normal * f.n_H + f.tangential * f.t_H);
      sum += scaled(w);
      magnitude += scaled(w).norm();
      if (last) {  // the material point at the last record's pose (Model::pose's order: x0, θ, l)
        const Eigen::Vector3d q_last(last->pose.x0, last->pose.theta, last->pose.l);
        const Eigen::Vector2d before = m.to_hole_frame(q_last, ss.p_OC);
        f.slip = -(f.p_H - before).dot(f.t_H);
        if (last->active.contains(f.site) && f.slip < -1e-12 * m.length_scale) ++stats.reversed_slips;
      }
    }
    st.forces.push_back(f);
  }
  if (sr.sliding) {
    st.stable = stability_margin(m, sr.sol, kinds, prev) > -kFoldTolerance;
    if (!*st.stable) ++stats.unstable_steps;
  }
  st.wrench = m.support_wrench(sr.sol.q, sr.sol.deflection, sr.sliding ? sr.sol.fz : 0.0);
  if (!sr.sliding) st.wrench[1] = std::numeric_limits<double>::quiet_NaN();
  if (sr.sliding) {
    sum += scaled(st.wrench);
    magnitude += scaled(st.wrench).norm();
    st.balance_residual = magnitude > 0 ? sum.norm() / magnitude : 0.0;
  }
  const std::array<double, kMaxSites> gaps = m.gaps(sr.sol.q, kinds);
  st.min_gap = *std::min_element(gaps.begin(), gaps.begin() + static_cast<std::ptrdiff_t>(m.n));
  st.label = step_label(st, named.words);
  return st;
}

// The verdict on the last (stuck) step: wedged when its touching contacts can
// hold a self-balanced force set inside their friction cones (wedging.hpp,
// exact LP), else jammed.
template <class Sites>
void judge_stuck(const Model& m, BasicInsertionResult<Sites>& out) {
  const BasicInsertionStep<Sites>& st = out.steps.back();
  std::vector<FrictionContact> contacts;
  for (const BasicSiteForce<Sites>& f : st.forces)
    contacts.push_back({std::string(site_name(f.site)), f.p_H - Eigen::Vector2d(st.pose.x0, st.pose.l), f.n_H,
                        m.p.friction.mu});
  const WedgingResult wr = wedging_test(contacts);
  const bool wedge = wr.possible;
  out.outcome = wedge ? InsertionOutcome::Wedged : InsertionOutcome::Jammed;
  out.reason = fmt::format("{} at depth {:.6g}: no sliding equilibrium with a push on {} ({}); no push "
                           "moves the pegs on: the insertion force there is unbounded",
                           wedge ? "wedged" : "jammed", st.pose.l, site_names(st.active),
                           wedge ? "the contacts wedge: " + wr.reason
                                 : std::string("the support wrench is outside the state's slide region"));
  out.steps.back().reason = out.reason;
}

// What an event changes: sliding or stuck, the touching sites, and those of
// them on a chamfer face.
struct Signature {
  bool sliding = true;
  std::uint32_t active = 0, on_face = 0;
  friend bool operator==(const Signature&, const Signature&) = default;
};
Signature signature_of(const Model& m, const StepResult& sr) {
  Signature g;
  g.sliding = sr.sliding;
  g.active = (sr.sliding ? sr.sol.active : sr.touching).bits;
  const Kinds kinds = m.kinds_at(sr.sol.q);
  for (std::size_t i = 0; i < m.n; ++i)
    if ((g.active >> i & 1u) && kinds[i] == ChamferKind::ChamferFace) g.on_face |= std::uint32_t{1} << i;
  return g;
}

// The event from a to b in words: "contact closes: right.inner.tip; chamfer
// face -> wall: left.outer.tip", or the onset of no sliding equilibrium.
std::string event_name(const Model& m, const Signature& a, const Signature& b) {
  if (!b.sliding) return "no sliding equilibrium (onset of the jam or wedge)";
  std::string out;
  const auto add = [&](std::string_view what, std::uint32_t bits) {
    if (bits == 0) return;
    out += fmt::format("{}{}: {}", out.empty() ? "" : "; ", what, names_of(m, SiteBits{bits}));
  };
  add("contact closes", b.active & ~a.active);
  add("contact opens", a.active & ~b.active);
  const std::uint32_t both = a.active & b.active;
  add("chamfer face -> wall", both & a.on_face & ~b.on_face);
  add("wall -> chamfer face", both & b.on_face & ~a.on_face);
  return out;
}

// The event functions of a pose on its branch, each scaled to O(1) and
// positive while the branch holds (what an event changes, Signature): an
// inactive site's gap on its natural branch (/L), an active site's normal
// force (/F) and its distance to its branch's end (chamfer.hpp's
// branch_margin on the branch it is held on, /L), and the axial reaction
// (/F) while something touches: 2n + 1 of them, [0, n) the sites', [n, 2n)
// their margins, 2n the reaction.
// Followed past the event on the old active set and branches
// (solve_on_branch) they are continuous: the event is the first root of the
// first to cross.
constexpr std::size_t kMaxEventFunctions = 2 * kMaxSites + 1;
using EventValues = std::array<double, kMaxEventFunctions>;
std::size_t event_count(const Model& m) { return 2 * m.n + 1; }
EventValues event_values(const Model& m, const Solution& s) {
  EventValues v;
  v.fill(std::numeric_limits<double>::infinity());
  const std::array<double, kMaxSites> gaps = m.gaps(s.q, m.kinds_at(s.q));
  for (std::size_t i = 0; i < m.n; ++i) {
    if (!s.active.contains(i)) {
      v[i] = gaps[i] / m.length_scale;
      continue;
    }
    v[i] = s.normal[i] / m.force_scale;
    const double margin = m.branch_margin(s.q, i) / m.length_scale;
    if (s.kinds[i] == ChamferKind::ChamferFace) v[m.n + i] = -margin;
    else if (s.kinds[i] != ChamferKind::Open) v[m.n + i] = margin;
  }
  if (!s.active.empty()) v[2 * m.n] = s.fz / m.force_scale;
  return v;
}

// The model's domain: a tip corner bears on its hole's wall or chamfer face,
// both of which end at the mouths' plane (the face at its upper edge A, z =
// 0). A touching corner above that plane (z < 0) bears on the face's line
// where the hole has no face: the parts' top surface and the edge A are not
// in the model. A soft angular support far off the pegs' axis turns the pegs
// out of their holes so (a single peg 5.4 mm off P's origin at Kθ = 33 rode
// its face's line up past 0.7 rad). The run stops there, saying so
// (ModelLimitError). A corner above the plane that touches nothing is free.
// The first active tip site whose corner is above the plane (beyond 1e-9·L),
// m.n when none.
std::size_t above_mouth(const Model& m, const Solution& sol) {
  const double s = m.rotation(sol.q[1]).s, tol = 1e-9 * m.length_scale;
  for (std::size_t i = 0; i < m.n; ++i) {
    const RowSite site = m.sites[i];
    if (site.level != Level::Tip || !sol.active.contains(i)) continue;
    if (sol.q[2] - s * side_x(m.p.row, site) < -tol) return i;  // z of the corner (xs, 0) of P in H
  }
  return m.n;
}

[[noreturn]] void refuse_above_mouth(const Model& m, const Solution& sol, std::size_t i) {
  const Rotation r = m.rotation(sol.q[1]);
  const double xs = side_x(m.p.row, m.sites[i]), z = sol.q[2] - r.s * xs;
  throw ModelLimitError(fmt::format(
      "outside the model at depth {:.6g}: the tip corner of {} touches at x = {:.6g}, z = {:.2g}, above "
      "the mouths' plane, where its hole has no wall or chamfer face (the pegs turned by {:.3g} rad; the "
      "parts' top surface is not in the model)",
      sol.q[2], names_of(m, SiteBits{std::uint32_t{1} << i}), sol.q[0] + r.c * xs, z, sol.q[1]));
}

// The continuation over the depth (insertion.hpp): the steps of the user's
// grid, reached through internal steps of an adaptive length (not recorded),
// as an ODE integrator with event location: the step grows (doubling, at most
// 1/kMaxStepFraction of the depth range) while the signature stays the same,
// and is cut to just past the depth where the event functions, extrapolated
// linearly from the last step, predict that one crosses zero. Where the
// signature changes, the event is located to kEventTolerance in depth: by
// the Illinois variant of regula falsi on the old branch's first event
// function to cross (root_on_branch), each trial warm-started from the nearer
// end of the bracket; by bisection on the signature where no event function
// changes sign (a change of the equilibrium chosen, not the end of the old
// branch). The poses on both sides are recorded with the event: the peak force
// and every phase boundary do not depend on the grid. The trials use the
// active-set stage 1 (`trial_stage`) even when the run's is Ipopt; the
// event's far side is then solved again by the run's solver, and only when
// it disagrees (signature or pose) is the event located again with that one.
template <class Sites>
class Continuation {
 public:
  static constexpr double kMaxStepFraction = 8;      // the longest internal step: range / 8
  static constexpr double kFirstStepFraction = 64;   // the first: range / 64
  static constexpr double kMinStepFraction = 1e7;    // the shortest: range · 1e-7
  static constexpr double kRetryStepFraction = kMinStepFraction;  // a failed step is halved down to range · 1e-7
  static constexpr double kEventTolerance = 2.5e-11;  // × max(1, depth range): below 1e-9
  // Two events closer than this in depth are one (docs/insertion.md): a
  // phase shorter is below the depth resolution the runs agree on.
  static constexpr double kCoincidentEvents = 1e-9;

  Continuation(const Model& m, StageOne& stage1, StageOne& trial_stage, StageOne* fallback,
               const InsertionOptions& opt, BasicInsertionResult<Sites>& out)
      : m_(m), stage1_(stage1), trial_stage_(trial_stage), fallback_(fallback), opt_(opt), out_(out) {}
  Continuation(const Continuation&) = delete;  // prev_ refers into the object itself
  Continuation& operator=(const Continuation&) = delete;

  // The first record at `nominal` from the rest pose; false when it is stuck.
  bool begin(double nominal, const Solution& rest) {
    start_ = nominal;
    const double range = std::max(m_.p.depth_max - start_, 0.0);
    h_ = range / kFirstStepFraction;
    const StepResult sr = solve(nominal, rest, stage1_);
    if (const std::size_t i = sr.sliding ? above_mouth(m_, sr.sol) : m_.n; i < m_.n) refuse_above_mouth(m_, sr.sol, i);
    moved_to(sr, nominal, true);
    prev_signature_ = signature_of(m_, sr);
    return append(sr, nominal, rest, "");
  }

  // From the last pose to `target`, recording events on the way and the pose
  // at `target`; false when the run ended stuck.
  bool advance(double target) {
    const double range = std::max(m_.p.depth_max - start_, 0.0);
    const double h_max = range / kMaxStepFraction, h_min = range / kMinStepFraction;
    const double tol = kEventTolerance * std::max(1.0, range);
    while (prev_nominal_ < target) {
      poll_cancel();
      // A budget of internal steps: the run ends with a message, not after
      // the 1e7 shortest steps a branch that will not go on allows.
      if (++internal_steps_ > kStepBudget + kStepBudgetPerStep * static_cast<long>(m_.p.steps))
        throw SolverError(fmt::format("no progress at depth {:.6g}: {} internal steps taken, the continuation's "
                                      "budget (the step keeps failing and being halved)",
                                      m_.pose(prev_.q).l, internal_steps_ - 1));
      const double h = std::clamp(h_, h_min, h_max);
      const double next = cut_ > prev_nominal_ && cut_ < target ? cut_
                          : target - prev_nominal_ <= 1.25 * h  ? target
                                                                : prev_nominal_ + h;
      cut_ = -1;
      StepResult sr;
      // A step the minimiser cannot take from so far is halved, as an ODE
      // integrator rejects a step, warm-started again from the last pose,
      // down to range / kRetryStepFraction (finer than the old 1/4096
      // sub-grid); only a step that short goes to Ipopt (the fallback).
      const bool shortest = next - prev_nominal_ <= range / kRetryStepFraction;
      try {
        sr = solve(next, prev_, stage1_, false, shortest);
      } catch (const SolverError&) {
        if (shortest) throw;
        h_ = 0.5 * (next - prev_nominal_);
        continue;
      }
      if (sr.sliding && above_mouth(m_, sr.sol) < m_.n) {
        locate_model_limit(next, sr, tol, h_min);  // throws there, or hands back a shorter step
        continue;
      }
      const Signature sig = signature_of(m_, sr);
      if (sig == prev_signature_) {
        const EventValues after = event_values(m_, sr.sol);
        h_ = next_step(prev_events_, after, event_count(m_), next - prev_nominal_, h_max);
        h_ = std::min(h_, gap_cap(sr.sol, after, next - prev_nominal_));
        if (next == target && !append(sr, next, prev_, "")) return false;
        moved_to(sr, next, next == target, &after);
        continue;
      }
      h_ = std::max(h_min, 0.25 * (next - prev_nominal_));
      if (!locate(next, sr, sig, tol, next == target)) return false;
    }
    return true;
  }

 private:
  // The outcome of an event search between the last pose and `hi`: the last
  // trial on the old branch (lo_res at lo, none when no trial fell before the
  // event), the first past it (hi_res at hi, signature sig), or `none` when
  // the old branch, followed, reached `hi` after all.
  struct Located {
    double lo = 0, hi = 0;
    std::optional<StepResult> lo_res;
    StepResult hi_res;
    Signature sig;
    bool none = false;
  };

  // A step to `hi` whose end touches above the mouths' plane (`above`, the
  // model's limit: refuse_above_mouth): the crossing located by bisection to
  // `tol`, each trial from the last pose below, and the run ended there, at
  // a depth that does not depend on the grid. A trial that is stuck or on
  // another signature comes first: the continuation's next step ends there
  // (cut_), unless that is shorter than h_min.
  void locate_model_limit(double hi, StepResult above, double tol, double h_min) {
    double lo = prev_nominal_;
    Solution from = prev_;
    while (hi - lo > tol) {
      const double mid = 0.5 * (lo + hi);
      StepResult r;
      try {
        r = solve(mid, from, stage1_, true);
      } catch (const SolverError&) {
        break;  // no trial: the limit at hi
      }
      if (r.sliding && above_mouth(m_, r.sol) < m_.n) {
        hi = mid;
        above = std::move(r);
      } else if (!r.sliding || !(signature_of(m_, r) == prev_signature_)) {
        if (mid - prev_nominal_ < h_min) break;
        cut_ = mid;
        return;
      } else {
        lo = mid;
        from = r.sol;
      }
    }
    refuse_above_mouth(m_, above.sol, above_mouth(m_, above.sol));
  }

  // The next step's length after an accepted step of length h from the
  // event values `before` to `after`: twice h (at most h_max), cut to 1.1
  // times the distance at which a falling event function, extrapolated
  // linearly, reaches zero (so that the next step brackets it closely).
  // Functions within 1e-8 of zero are left out: round-off.
  static double next_step(const EventValues& before, const EventValues& after, std::size_t count, double h,
                          double h_max) {
    double next = std::min(2 * h, h_max);
    for (std::size_t k = 0; k < count; ++k) {
      if (!(after[k] > 1e-8) || !std::isfinite(after[k]) || !std::isfinite(before[k]) || !(after[k] < before[k]))
        continue;
      next = std::min(next, 1.1 * h * after[k] / (before[k] - after[k]));
    }
    return next;
  }

  // No growth past h while an open site's gap is within kGapMotions times
  // the change it would make over the doubled step at the last step's rate:
  // a contact that may close within the next step (whatever the sign of its
  // last change, which the linear prediction of next_step uses) is reached
  // by steps from close starts.
  // The gaps are the event values' (an inactive site's gap on its natural
  // branch, / L) where the site kept its branch (`after`: now's values). A
  // gap at or below 0 (touching within the checks' floor, unloaded: the
  // pinched pegs of a zero-width fit) is closed already and caps nothing; it
  // held the step at its length for good (1e5 steps of 7.5e-6 mm, then "no
  // progress", when round-off put it at −8.9e-17).
  static constexpr double kGapMotions = 4;
  double gap_cap(const Solution& now, const EventValues& after, double h) const {
    const Kinds natural = m_.kinds_at(now.q);
    for (std::size_t i = 0; i < m_.n; ++i) {
      if (now.active.contains(i) || now.kinds[i] == ChamferKind::Open ||
          prev_.kinds[i] == ChamferKind::Open)
        continue;
      const bool kept = natural[i] == now.kinds[i] && prev_natural_[i] == now.kinds[i] && !prev_.active.contains(i);
      const double gap = kept ? after[i] : m_.site(now.q, i, now.kinds[i]).gap / m_.length_scale;
      const double before = kept ? prev_events_[i] : m_.site(prev_.q, i, now.kinds[i]).gap / m_.length_scale;
      if (gap > 0 && gap < kGapMotions * 2 * std::abs(gap - before)) return h;
    }
    return std::numeric_limits<double>::infinity();
  }

  // A grid or internal step by `stage`, or (`trial`) a step of the event
  // search: trials follow the old branch by continuation even with
  // always_stage1 (a minimiser started near an event may jump to the other
  // branch before the old one ends). The active-set run's Ipopt fallback is
  // used for a trial, or when `fallback` (the shortest retry of a step).
  StepResult solve(double nominal, const Solution& from, StageOne& stage, bool trial = false,
                   bool fallback = false) {
    InsertionOptions opt = opt_;
    if (trial) opt.always_stage1 = false;
    const double z_s = support_depth(nominal);
    StepResult sr;
    if (&stage != &stage1_) {
      // The search's stage failing is no answer: the run's solver then.
      opt.solver = StepSolver::ActiveSet;
      try {
        sr = solve_step(m_, z_s, from, stage, opt, out_.stats);
      } catch (const SolverError&) {
        opt.solver = opt_.solver;
        sr = solve_step(m_, z_s, from, stage1_, opt, out_.stats);
      }
    } else {
      try {
        int budget = kCloserStarts;
        sr = trial ? solve_closer(z_s, from, stage, opt, budget) : solve_step(m_, z_s, from, stage, opt, out_.stats);
      } catch (const SolverError&) {
        // The active-set stage failing: Ipopt, when the run allows it
        // (InsertionOptions::ipopt_fallback).
        if (!fallback_ || !(trial || fallback)) throw;
        opt.solver = StepSolver::Ipopt;
        sr = solve_step(m_, z_s, from, *fallback_, opt, out_.stats);
      }
      // A stuck step claims that no sliding equilibrium exists, so one that
      // the active-set search finds and the checks pass refutes it: at a
      // contact's hand-over (a corner at a chamfer's lower edge, where the
      // wall and the mouth edge nearly coincide) Ipopt's multipliers name
      // three sites and the subsets from its guess miss the sliding pair
      // (the cross-check, benchmarks/results/insertion.md).
      if (!sr.sliding && &trial_stage_ != &stage1_) {
        opt.solver = StepSolver::ActiveSet;
        try {
          StepResult other = solve_step(m_, z_s, from, trial_stage_, opt, out_.stats);
          if (other.sliding) sr = std::move(other);
        } catch (const SolverError&) {
          // no second answer: the run's stands
        }
      }
    }
    if (!sr.sliding) refute_stuck(nominal, from, sr);
    stage1_since_ = stage1_since_ || sr.stage1;
    ipopt_since_ = ipopt_since_ || sr.ipopt;
    if (trial) ++out_.stats.event_solves;
    return sr;
  }

  // A stuck step claims that no sliding equilibrium exists there. Where
  // events coincide (a corner at a chamfer's lower edge B: the corner leaving
  // its face, the mouth edge B appearing on the flank within the checks' floor
  // of touching) the searches from the old side's pose can miss the set that
  // slides. So the subsets of the old active sites, the stuck pose's touching
  // ones and those within 1e-9·L of touching (or penetrating) at the old pose
  // moved down with the support, nearest the old set first
  // (search_subsets), refute the claim when one passes the checks: the run
  // goes on with it, whichever solver it uses.
  void refute_stuck(double nominal, const Solution& from, StepResult& far) {
    const double z_s = support_depth(nominal);
    const Solution guess = moved_down(m_, from, z_s);
    SiteBits candidates{from.active.bits | far.touching.bits};
    const std::array<double, kMaxSites> gaps = m_.gaps(guess.q, guess.kinds);
    for (std::size_t i = 0; i < m_.n; ++i)
      if (gaps[i] <= 1e-9 * m_.length_scale) candidates.insert(i);
    const SubsetSearch sub = search_subsets(m_, candidates, from.active, guess, z_s, {}, out_.stats.newton_solves);
    if (!sub.found) return;
    far.sliding = true;
    far.sol = *sub.found;
    far.touching = SiteBits{};
  }

  // A trial whose stage 1 fails from `from`: from a closer start, the step
  // halved (the midpoint solved from `from`, then the trial from the
  // midpoint's pose), down to range / kRetryStepFraction and at most
  // kCloserStarts solves in all (`budget`).
  static constexpr int kCloserStarts = 64;
  StepResult solve_closer(double z_s, const Solution& from, StageOne& stage, const InsertionOptions& opt,
                          int& budget) {
    try {
      --budget;
      return solve_step(m_, z_s, from, stage, opt, out_.stats);
    } catch (const SolverError&) {
      const double z_from = m_.support_point(from.q).y(), range = std::max(m_.p.depth_max - start_, 0.0);
      if (budget <= 0 || !(std::abs(z_s - z_from) > range / kRetryStepFraction)) throw;
      const StepResult mid = solve_closer(0.5 * (z_from + z_s), from, stage, opt, budget);
      return solve_closer(z_s, mid.sol, stage, opt, budget);
    }
  }

  double support_depth(double nominal) const { return nominal - m_.p.compliance.lc * std::cos(m_.p.error.theta0); }

  // The last pose's branch (its active set and the sites' branches held)
  // followed to `nominal` from `from`; false when Newton does not get there.
  bool on_old_branch(double nominal, const Solution& from, Solution& out) {
    ++out_.stats.event_solves;
    return solve_on_branch(m_, prev_.active, prev_.kinds, support_depth(nominal), from, out,
                           out_.stats.newton_solves);
  }

  // The event located by its event function (see the class comment) between
  // the last pose and `hi`: the Illinois iteration on the live function
  // (positive at the last pose) whose root the bracket's ends put first,
  // switching to another when a trial shows that one crossing first; the far
  // side is the full step from the last trial before the root. Nullopt when
  // the old branch cannot be followed (Newton fails), no live function
  // crosses before hi, or the far side keeps the old signature: bisection then.
  std::optional<Located> root_on_branch(double hi, double tol, StageOne& stage) {
    // An open site whose gap is within the checks' floor of zero (−2.5e-14·L:
    // round-off of a touching contact) touches: a falling gap closes it at
    // this pose. Its crossing is then at the bracket's start, the same
    // whichever side of zero round-off put the gap (a corner at a chamfer's
    // lower edge B: the mouth edge B meets the flank as the corner leaves the
    // face; 7e-15 in one run, −3.6e-14 in another, and the run that saw the
    // negative one found the closing 2.3e-9 deeper, where the gap passed the floor).
    EventValues v0 = prev_events_;
    for (std::size_t i = 0; i < m_.n; ++i)
      if (!prev_.active.contains(i) && v0[i] <= 0 && v0[i] >= m_.gap_floor / m_.length_scale)
        v0[i] = std::numeric_limits<double>::denorm_min();
    const std::size_t count = event_count(m_);
    const auto live = [&](std::size_t k) { return v0[k] > 0; };
    double a = prev_nominal_, b = hi;
    Solution sa = prev_, sb;
    if (!on_old_branch(b, sa, sb)) return std::nullopt;
    EventValues va = v0, vb = event_values(m_, sb);
    const auto past = [&](const EventValues& v) {
      for (std::size_t k = 0; k < count; ++k)
        if (live(k) && !(v[k] > 0)) return true;
      return false;
    };
    // The crossing function whose linear interpolation puts its root first.
    const auto first_to_cross = [&]() {
      std::size_t best = count;
      double at = std::numeric_limits<double>::infinity();
      for (std::size_t k = 0; k < count; ++k) {
        if (!live(k) || vb[k] > 0) continue;
        const double t = std::isfinite(va[k]) ? va[k] / (va[k] - vb[k]) : 0.5;
        if (t < at) at = t, best = k;
      }
      return best;
    };
    if (!past(vb)) return std::nullopt;
    std::size_t k = first_to_cross();
    int side = 0;  // which end moved last: +1 a, −1 b
    double scale_a = 1, scale_b = 1, width = b - a;
    for (int it = 0; b - a > tol; ++it) {
      if (it == 200) return std::nullopt;
      const double fa = va[k] * scale_a, fb = vb[k] * scale_b, mid = 0.5 * (a + b);
      double x = std::isfinite(fa) && fa > fb ? (a * fb - b * fa) / (fb - fa) : mid;
      // Every fourth trial that has not halved the bracket since the last
      // such check bisects (the guard against slow one-sided convergence).
      if (it % 4 == 3) {
        if (b - a > 0.5 * width) x = mid;
        width = b - a;
      }
      const double edge = 0.45 * tol;
      if (!(x > a + edge)) x = std::min(a + edge, mid);
      if (!(x < b - edge)) x = std::max(b - edge, mid);
      Solution sx;
      if (!on_old_branch(x, x - a <= b - x ? sa : sb, sx)) return std::nullopt;
      const EventValues vx = event_values(m_, sx);
      if (!past(vx)) {
        a = x, sa = std::move(sx), va = vx;
        if (side == 1) scale_b *= 0.5;
        side = 1, scale_a = 1;
      } else {
        b = x, sb = std::move(sx), vb = vx;
        if (side == -1) scale_a *= 0.5;
        side = -1, scale_b = 1;
        if (const std::size_t k2 = first_to_cross(); k2 != k) k = k2, side = 0, scale_a = scale_b = 1;
      }
    }
    Located e;
    e.lo = a;
    if (a > prev_nominal_) {
      StepResult lo;
      lo.sliding = true;
      lo.sol = sa;
      lo.sol.kinds = m_.kinds_at(sa.q);  // the active sites' are the held ones there (not past)
      e.lo_res = std::move(lo);
    }
    // The far side: the full step just past the root. The checks accept a
    // gap down to Model::gap_floor, so a closing contact is seen where its
    // gap is 1.5 times that, by the bracket's slope; failing that a little
    // further on: steps of tol, doubling, up to hi.
    if (k < m_.n && !prev_.active.contains(k) && b > a) {
      const double slope = (va[k] - vb[k]) / (b - a), need = 1.5 * -m_.gap_floor / m_.length_scale + vb[k];
      if (slope > 0 && need > 0 && b + need / slope <= hi) b += need / slope;
    }
    StepResult far = solve(b, sa, stage, true);
    e.sig = signature_of(m_, far);
    for (double d = tol; e.sig == prev_signature_ && b + d <= hi; d *= 2) {
      far = solve(b + d, sa, stage, true);
      e.sig = signature_of(m_, far);
      if (e.sig != prev_signature_) b += d;
    }
    if (e.sig == prev_signature_) return std::nullopt;
    e.hi = b;
    e.hi_res = std::move(far);
    pass_stuck_point(e, hi, stage);
    return e;
  }

  // Bisection between the last pose (prev_nominal_) and `hi`, where the
  // signature is `sig`, by `stage`; each trial is solved from the nearest
  // pose before it that keeps the old signature (following the old branch as
  // far as it goes, whatever the grid).
  Located bisect(double hi, StepResult hi_res, Signature sig, double tol, StageOne& stage) {
    Located e;
    const double end = hi;
    double lo = prev_nominal_;
    std::optional<StepResult> lo_res;
    const auto from = [&]() -> const Solution& { return lo_res ? lo_res->sol : prev_; };
    while (hi - lo > tol) {
      const double mid = 0.5 * (lo + hi);
      if (mid <= lo || mid >= hi) break;
      StepResult r = solve(mid, from(), stage, true);
      const Signature g = signature_of(m_, r);
      if (g == prev_signature_) {
        lo = mid;
        lo_res = std::move(r);
      } else {
        hi = mid;
        hi_res = std::move(r);
        sig = g;
      }
    }
    if (lo_res) {
      StepResult again = solve(hi, from(), stage, true);
      if (signature_of(m_, again) == prev_signature_) {
        e.none = true;
        e.hi = hi;
        e.hi_res = std::move(again);
        e.lo_res = std::move(lo_res);
        return e;
      }
      hi_res = std::move(again);
      sig = signature_of(m_, hi_res);
    }
    e.lo = lo;
    e.hi = hi;
    e.lo_res = std::move(lo_res);
    e.hi_res = std::move(hi_res);
    e.sig = sig;
    pass_stuck_point(e, end, stage);
    return e;
  }

  // A stuck point that the old branch meets only where a contact closes or
  // opens (its gap and its normal force both 0 to round-off, where the
  // checks refuse both sets) is not a jam: the pegs slide on just past it.
  // The first depth past it that slides, found 1e-9 to 1e-5 of the range on
  // (not beyond `end`) and then narrowed by bisection to the events'
  // tolerance, stands for the far side: where the checks first pass is a
  // depth, not the first of a fixed ladder of probes (two runs whose stage 2
  // had been warmed differently found the ladder's first sliding rung one
  // rung apart: the cross-check, benchmarks/results/insertion.md).
  void pass_stuck_point(Located& e, double end, StageOne& stage) {
    const double range = std::max(m_.p.depth_max - start_, 0.0);
    const Solution& from = e.lo_res ? e.lo_res->sol : prev_;
    double stuck = e.hi;
    for (double f = 1e-9; !e.sig.sliding && f <= 1.001e-5 && e.hi + f * range <= end; f *= 10) {
      StepResult past = solve(e.hi + f * range, from, stage, true);
      if (!past.sliding) {
        stuck = e.hi + f * range;
        continue;
      }
      double slides = e.hi + f * range;
      const double tol = kEventTolerance * std::max(1.0, range);
      while (slides - stuck > tol) {
        const double mid = 0.5 * (stuck + slides);
        StepResult r = solve(mid, from, stage, true);
        if (!r.sliding) {
          stuck = mid;
          continue;
        }
        slides = mid;
        past = std::move(r);
      }
      e.hi = slides;
      e.hi_res = std::move(past);
      e.sig = signature_of(m_, e.hi_res);
    }
  }

  // The event between the last pose and `hi` (signature sig there), by
  // `stage`: by its event function, else by bisection.
  Located find_event(double hi, const StepResult& hi_res, Signature sig, double tol, StageOne& stage) {
    if (std::optional<Located> e = root_on_branch(hi, tol, stage)) return std::move(*e);
    return bisect(hi, hi_res, sig, tol, stage);
  }

  // The same step by both solvers: the signature, and the pose to 1e-9 of
  // the model's length scale.
  bool same_step(const StepResult& a, const StepResult& b) const {
    return signature_of(m_, a) == signature_of(m_, b) &&
           (a.sol.q - b.sol.q).cwiseAbs().maxCoeff() <= 1e-9 * (m_.length_scale + m_.p.compliance.lc);
  }

  // Locates the event and records both sides, then moves on from the far
  // one. When the old branch, followed, reaches `hi` after all, there was no
  // event (the jump came from the sub-step's length): the run goes on from
  // there (recorded when `hi` is the grid's target).
  bool locate(double hi, const StepResult& hi_res, Signature sig, double tol, bool hi_is_target) {
    Located e = find_event(hi, hi_res, sig, tol, trial_stage_);
    if (&trial_stage_ != &stage1_ && (!e.none || hi_is_target) && e.hi_res.stage1) {
      // The cross-check: the run's own solver at the far side when the
      // search's stage 1 gave it (the old branch's side is continued
      // without stage 1).
      const Solution& before = e.lo_res ? e.lo_res->sol : prev_;
      StepResult own = solve(e.hi, before, stage1_, true);
      if (same_step(own, e.hi_res))
        e.hi_res = std::move(own);
      else
        e = find_event(hi, hi_res, sig, tol, stage1_);
    }
    const Solution& before = e.lo_res ? e.lo_res->sol : prev_;
    if (!e.none && !e.sig.sliding) {
      e.hi_res = stuck_at_onset(m_, before);
      e.hi = e.lo_res ? e.lo : prev_nominal_;
    }
    if (e.none) {
      if (hi_is_target && !append(e.hi_res, e.hi, before, "")) return false;
      moved_to(e.hi_res, e.hi, hi_is_target);
      return true;
    }
    // Two events whose roots lie within the location accuracy are one (a
    // corner at a chamfer's lower edge B: the corner leaves its face and the
    // mouth edge B closes on the flank as it does; or a hand-over from one
    // tip to another whose shared phase is shorter than 1e-9). The phase
    // between them has no length, or none the runs resolve: whether a run
    // records it is the root search's, not the run's. So the last event's far
    // side gives way to this one's, named from the state before the two, and
    // its side before is renamed.
    const double root = e.lo_res ? e.lo : prev_nominal_;
    std::string what;
    if (prev_is_event_ && root - prev_nominal_ <= std::max(tol, kCoincidentEvents)) {
      what = event_name(m_, before_last_event_, e.sig);
      out_.steps.pop_back();
      if (!out_.steps.empty() && out_.steps.back().event.starts_with("before: "))
        out_.steps.back().event = "before: " + what;
    } else {
      what = event_name(m_, prev_signature_, e.sig);
      before_last_event_ = prev_signature_;
      // The side before: the last trial on the old branch, or the pose the
      // search started from when no trial fell before the event.
      if (e.lo_res && !append(*e.lo_res, e.lo, prev_, "before: " + what)) return false;
      if (!e.lo_res && !prev_recorded_ && !append(prev_res_, prev_nominal_, prev_, "before: " + what))
        return false;
    }
    if (!append(e.hi_res, e.hi, before, what)) return false;
    moved_to(e.hi_res, e.hi, true);
    prev_is_event_ = true;
    prev_signature_ = e.sig;
    return true;
  }

  // Records a step; false (after the verdict) when it is stuck.
  bool append(const StepResult& sr, double nominal, const Solution& before, std::string event) {
    if (!opt_.record_steps && sr.sliding) {
      // Not recorded (InsertionOptions::record_steps): the pose and the
      // support wrench, for the peak force and the result's depth.
      BasicInsertionStep<Sites> st;
      st.support_depth = nominal;
      st.pose = m_.pose(sr.sol.q);
      st.wrench = m_.support_wrench(sr.sol.q, sr.sol.deflection, sr.sol.fz);
      out_.peak_fz = std::max(out_.peak_fz, st.wrench[1]);
      out_.steps.clear();
      out_.steps.push_back(std::move(st));
      return true;
    }
    if (!opt_.record_steps) out_.steps.clear();
    const BasicInsertionStep<Sites>* last = out_.steps.empty() ? nullptr : &out_.steps.back();
    BasicInsertionStep<Sites> st = record_step<Sites>(m_, sr, before, last, out_.stats, named_);
    st.support_depth = nominal;
    st.stage1 = stage1_since_;  // here or at the unrecorded poses since the last record
    st.ipopt = ipopt_since_;
    stage1_since_ = ipopt_since_ = false;
    st.event = std::move(event);
    if (sr.sliding)
      st.ratios = force_ratios(st);
    else if (!out_.steps.empty() && out_.steps.back().state.mode == st.state.mode)
      st.ratios = out_.steps.back().ratios;
    // Stuck: the point's limit as the push grows, (0, Lc·sin θ / r) (the
    // axial reaction at S has the moment arm Lc·sin θ about O).
    if (!sr.sliding)
      st.diagram_point = Eigen::Vector2d(0.0, m_.p.compliance.lc * std::sin(st.pose.theta) / m_.moment_radius);
    else if (st.wrench[1] > 0)
      st.diagram_point = Eigen::Vector2d(st.wrench[0] / st.wrench[1], st.wrench[2] / (m_.moment_radius * st.wrench[1]));
    // The region of a state's contacts (none while free or on a chamfer face).
    if (st.diagram_point && !st.active.empty() && !st.on_chamfer)
      st.margin = Naming<Sites>::margin(m_, st, *st.diagram_point);
    if (sr.sliding) out_.peak_fz = std::max(out_.peak_fz, st.wrench[1]);
    out_.steps.push_back(std::move(st));
    if (sr.sliding) return true;
    judge_stuck(m_, out_);
    return false;
  }

  // The last pose is now sr's (its event values given when computed already).
  void moved_to(const StepResult& sr, double nominal, bool recorded, const EventValues* events = nullptr) {
    prev_res_ = sr;
    prev_events_ = events ? *events : event_values(m_, sr.sol);
    prev_natural_ = m_.kinds_at(sr.sol.q);
    prev_nominal_ = nominal;
    prev_recorded_ = recorded;
    prev_is_event_ = false;  // locate() sets it after an event's far side
  }

  const Model& m_;
  StageOne& stage1_;
  StageOne& trial_stage_;  // the event search's stage 1 (the active-set one)
  StageOne* fallback_;     // Ipopt, for the steps the active-set run's stage 1 fails (or none)
  const InsertionOptions& opt_;
  BasicInsertionResult<Sites>& out_;
  double start_ = 0, prev_nominal_ = 0;
  double h_ = 0;  // the next internal step's length
  double cut_ = -1;  // the next step's end when a model-limit search cut it (locate_model_limit)
  StepResult prev_res_;  // the last pose solved, recorded or not
  const Solution& prev_ = prev_res_.sol;  // its solution
  EventValues prev_events_{};  // event_values of prev_, and its natural branches (of its gaps)
  Kinds prev_natural_{};
  bool prev_recorded_ = false;
  bool stage1_since_ = false, ipopt_since_ = false;
  Signature prev_signature_;
  bool prev_is_event_ = false;    // the last pose is an event's far side, recorded
  Signature before_last_event_;  // the signature before that event
  NamedState<Sites> named_;  // record_step's last state named
  static constexpr long kStepBudget = 100000, kStepBudgetPerStep = 100;
  long internal_steps_ = 0;
};

// Consecutive steps with the same label, as depth intervals.
template <class Step>
std::vector<Phase> phases_of(const std::vector<Step>& steps) {
  std::vector<Phase> phases;
  for (const Step& s : steps) {
    if (phases.empty() || phases.back().state != s.label)
      phases.push_back({s.label, s.pose.l, s.pose.l});
    else
      phases.back().to = s.pose.l;
  }
  return phases;
}

// The paper's ratios k, q from a step's normal forces (insertion.hpp);
// `pair_of` names a step's site as the pair's.
template <class Step, class PairOf>
ForceRatios ratios_of(const Step& s, PairOf pair_of) {
  ForceRatios kq;
  if (!s.state.mode) return kq;
  const std::vector<Contact> contacts = mode_contacts(*s.state.mode, s.state.tilt);
  const auto normal_at = [&](Site site) {
    for (const auto& f : s.forces)
      if (pair_of(f.site) == site) return f.normal;
    return 0.0;
  };
  for (const Contact& c : contacts) {
    if (c.ratio == Ratio::None) continue;
    const double tied = normal_at(site_of(c));
    const double base = normal_at(site_of(contacts[static_cast<std::size_t>(c.tied_to)]));
    const double ratio = base > 0 ? tied / base : tied > 0 ? std::numeric_limits<double>::infinity() : 1.0;
    (c.ratio == Ratio::K ? kq.k : kq.q) = ratio;
  }
  return kq;
}

// The checks of the support and the run, shared by the pair and the row: r
// is the pegs' mean radius.
void validate_support(const Compliance& c, const SupportError& e, double depth_max, int steps, double r) {
  const auto positive = [](double v, const char* field) {
    if (!std::isfinite(v) || !(v > 0))
      throw InputError(fmt::format("{} must be a finite number > 0 (got {})", field, v));
  };
  positive(c.kx, "compliance: KX (lateral stiffness)");
  positive(c.ktheta, "compliance: KTHETA (angular stiffness)");
  if (!std::isfinite(c.lc) || c.lc < 0)
    throw InputError(fmt::format("compliance: LC (height of the compliance centre above the tips) "
                                 "must be a finite number >= 0 (got {})", c.lc));
  validate_scales(c, r);
  if (!std::isfinite(e.eps0))
    throw InputError(fmt::format("error: EPS0 (lateral error) must be finite (got {})", e.eps0));
  if (!std::isfinite(e.theta0) || !(std::abs(e.theta0) < kInsertionTiltLimit))
    throw InputError(fmt::format(
        "error: THETA0 (angular error) must be finite with |THETA0| < {} rad (got {})",
        kInsertionTiltLimit, e.theta0));
  if (!std::isfinite(depth_max) || !(depth_max > 0))  // fields named as errors.hpp says
    throw InputError(Field{"depth_max"}, fmt::format(" must be a finite number > 0 (got {})", depth_max));
  // The depth against the pegs' size, by the rule of the other scales
  // (scales.hpp): a depth of 1e-300 (or a subnormal one through Python, which
  // the command line's parser refuses) has steps no double resolves.
  if (const double ratio = depth_max / r; !(ratio >= kScaleLo && ratio <= kScaleHi))
    throw InputError(Field{"depth_max"},
                     fmt::format(" = {:.3g} is out of scale with the pegs: depth/r = {:.3g} (allowed 1e-12 to "
                                 "1e12; double precision cannot resolve the steps beyond)",
                                 depth_max, ratio));
  if (steps <= 0 || steps > 1000000)
    throw InputError(fmt::format("steps must be between 1 and 1000000 (got {})", steps));
}

void require_below_sharp_edges(double depth_max, double start) {
  if (!(depth_max > start))
    throw InputError(Field{"depth_max"}, fmt::format(" {} must exceed the depth {:.6g} at which the tilted tips "
                                                     "are below the sharp mouth edges", depth_max, start));
}

// The run from the first record at `start` (insertion.hpp), either naming.
template <class Sites>
BasicInsertionResult<Sites> run(const Model& m, double start, const InsertionOptions& opt) {
  const RowInsertionProblem& p = m.p;
  BasicInsertionResult<Sites> out;
  if (opt.ipopt_max_iterations < 0)
    throw InputError(fmt::format("the Ipopt iteration limit must be >= 0 (got {})", opt.ipopt_max_iterations));
  // Stage 1's solver for the run (Ipopt's application is built only when asked for).
  const std::unique_ptr<StageOne> stage1 = opt.solver == StepSolver::Ipopt
                                               ? make_ipopt_stage(m, opt.ipopt_max_iterations, out.stats)
                                               : make_active_set_stage(m, out.stats);
  Solution rest;
  rest.q = m.rest(start - p.compliance.lc * std::cos(p.error.theta0));
  rest.kinds = m.kinds_at(rest.q);
  // The event search's stage 1: the active-set solver (checked against the
  // run's at each event, Continuation).
  std::unique_ptr<StageOne> trial_stage;
  if (opt.solver == StepSolver::Ipopt) trial_stage = make_active_set_stage(m, out.stats);
  // The active-set run's fallback (its application is built at its first solve).
  std::unique_ptr<StageOne> fallback;
  if (opt.solver == StepSolver::ActiveSet && opt.ipopt_fallback)
    fallback = make_ipopt_stage(m, opt.ipopt_max_iterations, out.stats);
  if (opt.record_steps) out.steps.reserve(static_cast<std::size_t>(p.steps) + 64);  // the grid and some events
  Continuation<Sites> cont{m, *stage1, trial_stage ? *trial_stage : *stage1, fallback.get(), opt, out};
  if (cont.begin(start, rest))
    for (int k = 1; k <= p.steps && cont.advance(start + (p.depth_max - start) * k / p.steps); ++k) {
    }
  out.depth = out.steps.back().pose.l;
  if (opt.record_steps) out.phases = phases_of(out.steps);
  return out;
}

}  // namespace

ForceRatios force_ratios(const InsertionStep& s) {
  return ratios_of(s, [](Site site) { return site; });
}
ForceRatios force_ratios(const RowInsertionStep& s) {
  return ratios_of(s, [](RowSite site) { return pair_site(site); });
}

Geometry diagram_geometry(const InsertionProblem& p, double depth) {
  return Geometry{p.parts, p.friction, std::max(depth - p.chamfer.height(), 1e-9 * p.parts.sp)};
}

double diagram_depth(const Row& row, double depth) {
  double hc = 0;
  for (const RowHole& h : row.holes) hc = std::max(hc, h.chamfer.height());
  const double extent = holes_extent(row);
  return std::max(depth - hc, 1e-9 * extent);
}

std::string_view step_solver_name(StepSolver s) { return s == StepSolver::Ipopt ? "ipopt" : "active-set"; }

StepSolver parse_step_solver(std::string_view name, std::string_view field) {
  if (name == "active-set") return StepSolver::ActiveSet;
  if (name == "ipopt") return StepSolver::Ipopt;
  throw InputError(fmt::format("{} must be active-set or ipopt (got '{}')", field, echo(name)));
}

std::string_view outcome_name(InsertionOutcome o) {
  switch (o) {
    case InsertionOutcome::Inserted: return "inserted";
    case InsertionOutcome::Jammed: return "jammed";
    case InsertionOutcome::Wedged: return "wedged";
  }
  return "?";
}

void validate(const InsertionProblem& p) {
  validate(p.friction);
  validate(p.parts, p.holes);
  validate(p.parts, p.holes, p.chamfer);
  validate_support(p.compliance, p.error, p.depth_max, p.steps, p.parts.r());
  // The tips' midpoint lands at x = ε0 + Lc·sin θ0; the offsets that fit
  // untilted are [lo, hi] (states.hpp: fit at θ = 0, independent of depth).
  const FitInterval f = fit(p.parts, p.holes, 1.0, 0.0);
  const double x_land = p.error.eps0 + p.compliance.lc * std::sin(p.error.theta0);
  // The chamfer catches a landing up to its width outside [lo, hi]; a
  // zero-width fit lands exactly on its one offset, so within the round-off of
  // the numbers that place it (parts.hpp round_off, and Lc's) it enters. With
  // unequal clearances near a zero-width fit, [lo, hi] can lie to one side of
  // 0: then the message names the interval.
  const double slack = round_off(p.parts, p.holes) + 16 * std::numeric_limits<double>::epsilon() * p.compliance.lc;
  const double w = p.chamfer.width;
  if (x_land > f.hi + w + slack || x_land < f.lo - w - slack) {
    if (f.lo <= 0 && f.hi >= 0)
      throw InputError(fmt::format("does not enter: lateral error {:.6g} > chamfer {:.6g} + clearance {:.6g} (",
                                   std::abs(x_land), w, x_land >= 0 ? f.hi : -f.lo),
                       Field{"error.eps0"}, ")");
    throw InputError(fmt::format("does not enter: the tips land at x = {:.6g}, outside the fit [{:.6g}, {:.6g}] "
                                 "widened by the chamfer {:.6g} (",
                                 x_land, f.lo, f.hi, w),
                     Field{"error.eps0"}, ")");
  }
  if (p.chamfer.width == 0) require_below_sharp_edges(p.depth_max, sharp_edge_depth(p));
}

void validate(const RowInsertionProblem& p) {
  validate(p.friction);
  validate(p.row);
  const Row& row = p.row;
  if (row.size() > kMaxInsertionPegs)
    throw InputError(Field{"peg"}, fmt::format(": the insertion takes at most {} pegs (got {}): its contact sets "
                                               "are {}-site masks",
                                               kMaxInsertionPegs, row.size(), 4 * kMaxInsertionPegs));
  validate_support(p.compliance, p.error, p.depth_max, p.steps, moment_radius(row));
  // P's origin lands at x = ε0 + Lc·sin θ0; peg i's flanks are caught by its
  // hole's chamfer faces when h_i − R_i − W_i ≤ x0 + p_i − r_i and
  // x0 + p_i + r_i ≤ h_i + R_i + W_i (untilted), within the round-off of the
  // numbers that place them.
  const double x_land = p.error.eps0 + p.compliance.lc * std::sin(p.error.theta0);
  const double extent = holes_extent(row);
  const double slack = 16 * std::numeric_limits<double>::epsilon() * (extent + p.compliance.lc);
  double lo = -std::numeric_limits<double>::infinity(), hi = std::numeric_limits<double>::infinity();
  bool sharp = false;
  for (int i = 0; i < row.size(); ++i) {
    const RowPeg& peg = row.pegs[static_cast<std::size_t>(i)];
    const RowHole& h = row.holes[static_cast<std::size_t>(i)];
    lo = std::max(lo, h.x - h.R - h.chamfer.width - peg.x + peg.r);
    hi = std::min(hi, h.x + h.R + h.chamfer.width - peg.x - peg.r);
    sharp = sharp || h.chamfer.width == 0;
  }
  if (x_land > hi + slack || x_land < lo - slack)
    throw InputError(fmt::format("does not enter: P's origin lands at x = {:.6g}, outside [{:.6g}, {:.6g}], "
                                 "where every peg lands within its hole's mouth and chamfer (",
                                 x_land, lo, hi),
                     Field{"error.eps0"}, ")");
  if (sharp) require_below_sharp_edges(p.depth_max, sharp_edge_depth(p));
}

InsertionResult insert(const InsertionProblem& p, const InsertionOptions& opt) {
  validate(p);
  const Model m(p);
  // The nominal tip depth of the first record: the top surface with a chamfer,
  // just below the sharp edges without one (tilted tips all in their holes).
  const double start = p.chamfer.width > 0 ? 0.0 : sharp_edge_depth(p) * (1 + 1e-9) + 1e-9 * m.length_scale;
  return run<PairSites>(m, start, opt);
}

RowInsertionResult insert(const RowInsertionProblem& p, const InsertionOptions& opt) {
  validate(p);
  const Model m(p);
  // As the pair's: the top surface when every hole has a chamfer, else just
  // below the sharp edges.
  bool chamfered = true;
  for (const RowHole& h : p.row.holes) chamfered = chamfered && h.chamfer.width > 0;
  const double start = chamfered ? 0.0 : sharp_edge_depth(p) * (1 + 1e-9) + 1e-9 * m.length_scale;
  return run<RowSites>(m, start, opt);
}

}  // namespace dualpeg
