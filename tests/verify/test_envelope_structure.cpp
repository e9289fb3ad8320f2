// The extremum structure that the envelope's exact reference relies on
// (lib/include/dualpeg/envelope.hpp), proved with GiNaC on the symbolic model
// built from lib's own contact sites:
//   1. at fixed X and μ the "+" line is affine in t = k/(1+k) (and in t_q), so
//      its extremes over a k-range are at the range ends;
//   2. ∂Y/∂t, itself affine in X, vanishes at one end of the strip |X| ≤ 1/μ
//      (the cone apex), so it keeps one sign over the strip;
//   3. in μ the line is A·μ + B/μ + C: μ·Y is a polynomial of degree ≤ 2 in μ.
#include <catch2/catch.hpp>
#include <ginac/ginac.h>

#include "dualpeg/verify/expr.hpp"
#include "dualpeg/verify/model.hpp"

using namespace dualpeg;
using namespace dualpeg::verify;
using GiNaC::ex;

namespace {

bool vanishes(const ex& e) { return GiNaC::normal(e).is_zero(); }

struct Case {
  Mode mode;
  Pegs pegs;
};

}  // namespace

TEST_CASE("the envelope's extremum structure holds symbolically") {
  const Symbols& s = symbols();
  const GiNaC::symbol t("t"), tq("t_q");
  const Case cases[] = {{Mode::ThreePointOuter, Pegs::Equal},
                        {Mode::ThreePointInner, Pegs::Equal},
                        {Mode::FourPoint, Pegs::Unequal}};
  for (const auto& c : cases) {
    INFO(mode_name(c.mode));
    const ex r = c.pegs == Pegs::Equal ? ex(s.r) : (s.r1 + s.r2) / 2;
    const SymbolicLine line = sliding_line(symbolic_contacts(c.mode, Tilt::Plus, c.pegs), r);
    REQUIRE_FALSE(line.vertical);
    // k = t/(1 − t) maps t ∈ [0, 1) onto k ∈ [0, ∞).
    const ex Y = line.at(s.X).subs(GiNaC::lst{s.k == t / (1 - t), s.q == tq / (1 - tq)});
    for (const GiNaC::symbol& share : {t, tq}) {
      if (share == tq && c.mode != Mode::FourPoint) continue;
      // 1. affine in the share.
      REQUIRE(vanishes(Y.diff(share, 2)));
      // 2. the slope in the share is zero at one end of the strip.
      const ex dY = GiNaC::normal(Y.diff(share));
      const bool left = vanishes(dY.subs(s.X == -1 / s.mu));
      const bool right = vanishes(dY.subs(s.X == 1 / s.mu));
      REQUIRE((left || right));
      REQUIRE_FALSE((left && right));  // and is not identically zero
    }
    // 3. μ·Y is a polynomial of degree ≤ 2 in μ (at fixed X, t, t_q).
    const ex muY = GiNaC::normal(s.mu * Y);
    REQUIRE_FALSE(GiNaC::denom(muY).has(s.mu));
    REQUIRE(GiNaC::numer(muY).degree(s.mu) <= 2);
  }
}
