// Stage 2's equations (lib/src/insertion_equilibrium.hpp, internal to the
// library): the exact Jacobian against central differences of the residual
// (a different computation: no derivative of the code under test) on random
// states of every branch kind, both friction directions, with and without
// an arm (Lc), at poses off the equilibrium (gaps and balance not zero).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

#include "../../lib/src/insertion_equilibrium.hpp"
#include "../common/random_insertion.hpp"

using namespace dualpeg;
using namespace dualpeg::insertion;

using dualpeg_test::Draw;
using dualpeg_test::random_parts_and_wrist;

namespace {


InsertionProblem random_problem(Draw& d) {
  InsertionProblem p = random_parts_and_wrist(d, 0.05);
  p.error = {d.in(-0.5, 0.5), d.sign() * d.log_in(1e-4, 1e-2)};
  p.depth_max = 10;
  p.steps = 10;
  return p;
}

}  // namespace

TEST_CASE("stage 2's exact Jacobian matches central differences on every branch kind (issue 22)", "[insertion]") {
  Draw d(2201);
  int kind_seen[4] = {0, 0, 0, 0}, friction_seen[2] = {0, 0};
  double worst = 0;
  for (int run = 0; run < 400; ++run) {
    const InsertionProblem p = random_problem(d);
    const Model m(p);
    // A random active set and branches: a tip site on its wall or chamfer
    // face (a face only with a chamfer), a mouth site on its edge.
    SiteBits active;
    Kinds kinds{};
    for (std::size_t i = 0; i < m.n; ++i) {
      const Site s = kAllSites[i];
      kinds[i] = s.level == Level::Tip
                     ? (p.chamfer.width > 0 && d.unit() < 0.5 ? ChamferKind::ChamferFace : ChamferKind::Wall)
                     : ChamferKind::MouthEdge;
      if (d.unit() < 0.35) active.insert(i);
    }
    if (active.empty()) active.insert(d.rng() % m.n);
    const double depth = d.in(0.05, 10), lc = p.compliance.lc;
    const double theta = p.error.theta0 + d.in(-3e-3, 3e-3);
    const Eigen::Vector3d at(d.in(-0.3, 0.3) + lc * std::sin(theta), theta, depth);
    const ActiveSetEquations eq(m, active, kinds, depth - 0.02 - lc, at);
    const int n = eq.size(), k = n - 4;
    NewtonVector u(n), typical(n);
    u << d.in(-0.2, 0.2), d.in(-2e-3, 2e-3), depth + d.in(-0.05, 0.05),
        NewtonVector::NullaryExpr(k, [&](Eigen::Index) { return d.log_in(1e-2, 10) * m.force_scale; }),
        d.in(-1, 2) * m.force_scale;
    typical << m.length_scale, 1.0, m.length_scale, NewtonVector::Constant(k, m.force_scale), m.force_scale;
    for (int j = 0; j < k; ++j) {
      ++kind_seen[static_cast<int>(kinds[eq.site(j)])];
      // the friction's direction (insertion_model.hpp): t = ±J·n by the sign of n_x
      const SiteState st = m.site(m.pose_of(u.head<2>(), u[2]), eq.site(j), kinds[eq.site(j)]);
      ++friction_seen[normal_in_hole_frame(m.pose(at), st).x() < 0 ? 0 : 1];
    }
    const NewtonMatrix jac = eq.jacobian(u);
    REQUIRE(jac.rows() == n);
    REQUIRE(jac.cols() == n);
    for (int c = 0; c < n; ++c) {
      // Central differences, Richardson-extrapolated: O(h⁴); h not smaller,
      // for the round-off of the residual (positions of size Lc) over h.
      const double h = 1e-4 * typical[c];
      const auto diff = [&](double step) {
        NewtonVector up = u, um = u;
        up[c] += step;
        um[c] -= step;
        return NewtonVector((eq.residual(up) - eq.residual(um)) / (2 * step));
      };
      const NewtonVector fd = (4 * diff(h) - diff(2 * h)) / 3;
      for (int r = 0; r < n; ++r) {
        // Both scaled by the column's typical size: a dimensionless change of row r.
        const double a = jac(r, c) * typical[c], b = fd[r] * typical[c];
        const double err = std::abs(a - b) / (1 + std::abs(b));
        worst = std::max(worst, err);
        INFO("run " << run << ", row " << r << ", column " << c << ", sites " << int(active.bits) << ": " << a << " vs " << b);
        REQUIRE(err <= 1e-7);
      }
    }
  }
  // Every branch kind that has equations and both friction directions were met.
  CHECK(kind_seen[static_cast<int>(ChamferKind::Wall)] > 50);
  CHECK(kind_seen[static_cast<int>(ChamferKind::ChamferFace)] > 50);
  CHECK(kind_seen[static_cast<int>(ChamferKind::MouthEdge)] > 50);
  CHECK(friction_seen[0] > 50);
  CHECK(friction_seen[1] > 50);
  WARN("worst relative difference " << worst);
}

TEST_CASE("stage 2's equations vanish at an equilibrium by hand, and Newton returns to it", "[insertion]") {
  // The left peg's outer tip corner on its wall, no arm, no friction, no
  // chamfer, equal pegs Sp = Sh = 30, r = 5, R = 5.025. By hand (parts.hpp):
  // the corner (−Sp/2 − r1, 0) = (−20, 0) in P meets the wall x = −Sh/2 − R1 =
  // −20.025 at x0 = −0.025 (θ = 0); with ε0 = −0.035 the spring is deflected
  // δx = 0.01 and pushes −Kx·δx = −0.1: the wall's N = 0.1 along +x balances
  // it, acting on the line through O (no moment: δθ = 0), F_z = 0, l = z_S.
  InsertionProblem p;
  p.parts.r1 = p.parts.r2 = 5;
  p.parts.sp = p.parts.sh = 30;
  p.holes = {5.025, 5.025};
  p.friction.mu = 0;
  p.compliance = {10, 1e4, 0};
  p.error = {-0.035, 0};
  p.depth_max = 5;
  p.steps = 5;
  const Model m(p);
  const Site left_outer_tip{Peg::Left, Side::Outer, Level::Tip};
  SiteBits active;
  active.insert(static_cast<std::size_t>(index(left_outer_tip)));
  const Kinds kinds = m.kinds_at(Eigen::Vector3d(0, 0, 2));
  const ActiveSetEquations eq(m, active, kinds, 2, Eigen::Vector3d(0, 0, 2));
  NewtonVector u(5);
  // δx = x0 − ε0 = −0.025 + 0.035: the corner on the wall, N = Kx·0.01 pushing +x.
  u << 0.01, 0, 2, 10 * 0.01, 0;
  const NewtonVector r = eq.residual(u);
  CHECK(r.lpNorm<Eigen::Infinity>() <= 1e-15);
  NewtonVector start = u;
  start[0] += 1e-3;
  start[3] *= 2;
  REQUIRE(eq.solve(start));
  CHECK(std::abs(start[0] - 0.01) <= 1e-13);  // the round-off of positions 20 mm from O
  CHECK(std::abs(start[3] - 0.1) <= 1e-13);
}

// A site's line on a branch (Model::line, insertion_step.hpp's StepContact)
// is constant on the branch: a tip corner's point and its wall's or face's
// normal and offset, a mouth edge's point B and its peg side's normal and
// offset (chamfer.hpp). The model takes it once a run, from the first pose
// asked; here it is taken afresh at random poses of every site on every
// branch with equations and compared with the first, to round-off of the
// parts' extent.
TEST_CASE("stage 2's line of a site is the same from every pose on its branch", "[insertion]") {
  Draw d(2414);
  int compared = 0;
  for (int run = 0; run < 100; ++run) {
    const InsertionProblem p = random_problem(d);
    const Model m(p);
    const double lc = p.compliance.lc, scale = m.length_scale + lc;
    const auto random_pose = [&] {
      const double theta = p.error.theta0 + d.in(-3e-3, 3e-3);
      return Eigen::Vector3d(d.in(-0.3, 0.3) + lc * std::sin(theta), theta, d.in(0.05, 10));
    };
    for (std::size_t i = 0; i < m.n; ++i)
      for (const ChamferKind kind : {ChamferKind::Wall, ChamferKind::ChamferFace, ChamferKind::MouthEdge}) {
        if (kind == ChamferKind::ChamferFace && p.chamfer.width == 0) continue;
        if ((kind == ChamferKind::MouthEdge) != (kAllSites[i].level == Level::Mouth)) continue;
        const StepContact& first = m.line(random_pose(), i, kind);
        for (int k = 0; k < 3; ++k) {
          const Eigen::Vector3d q = random_pose();
          const StepContact fresh = step_contact(m.pose(q), m.site(q, i, kind), kind, lc, static_cast<int>(i));
          INFO("run " << run << ", site " << site_name(kAllSites[i]) << ", " << chamfer_kind_name(kind));
          REQUIRE(fresh.line == first.line);
          CHECK((fresh.normal - first.normal).norm() <= 1e-15);
          CHECK((fresh.point - first.point).norm() <= 1e-14 * scale);
          CHECK(std::abs(fresh.offset - first.offset) <= 1e-14 * scale);
          ++compared;
        }
      }
  }
  CHECK(compared > 2000);
}
