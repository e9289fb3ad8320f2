// LineModel: values equal the lib's mode_line, derivatives equal finite
// differences of mode_line (not of LineModel itself).
#include <catch2/catch.hpp>

#include "dualpeg/errors.hpp"
#include "helpers.hpp"

using namespace dualpeg;
using envtest::random_geometry;

namespace {

// The lib's line value at share coordinates p = (t_k, t_q, μ).
double lib_value(Mode m, Tilt t, Geometry g, double X, const LineModel::Vec3& p) {
  g.friction.mu = p[2];
  return mode_line(m, t, g, {share_to_ratio(p[0]), share_to_ratio(p[1])}).at(X);
}

}  // namespace

TEST_CASE("LineModel reproduces the lib's sliding line and its derivatives") {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  int checked = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const Mode m = envtest::kRatioModes[trial % 3];
    const Tilt t = trial % 2 ? Tilt::Plus : Tilt::Minus;
    const Geometry g = random_geometry(rng, m != Mode::FourPoint || trial % 4 == 0);
    const LineModel model(m, t, g, g.friction.mu, 2.5 * g.friction.mu);
    for (int point = 0; point < 5; ++point) {
      const LineModel::Vec3 p{0.05 + 0.9 * u(rng), 0.05 + 0.9 * u(rng), g.friction.mu * (0.5 + 3 * u(rng))};
      const double X = (2 * u(rng) - 1) / p[2];
      LineModel::Vec3 grad;
      std::array<LineModel::Vec3, 3> hess;
      const double y = model.value(X, p, grad, hess);
      const double scale = 1 + std::abs(y);
      CHECK(y == Approx(lib_value(m, t, g, X, p)).epsilon(1e-12).margin(1e-12 * scale));
      CHECK(model.value(X, p) == Approx(y).epsilon(1e-14).margin(1e-14));
      // Central differences of the lib's model.
      // Steps relative to each coordinate's scale (μ may be small, Y ∝ 1/μ).
      const auto step = [&](int i, double h) { return i == 2 ? h * p[2] : h; };
      for (int i = 0; i < 3; ++i) {
        auto plus = p, minus = p;
        const double h = step(i, 1e-5);
        plus[i] += h, minus[i] -= h;
        const double fd =
            (lib_value(m, t, g, X, plus) - lib_value(m, t, g, X, minus)) / (2 * h);
        CHECK(grad[i] == Approx(fd).epsilon(1e-6).margin(1e-7 * scale));
        for (int j = 0; j < 3; ++j) {
          auto pp = p, pm = p, mp = p, mm = p;
          const double hi = step(i, 1e-4), hj = step(j, 1e-4);
          pp[i] += hi, pp[j] += hj;
          pm[i] += hi, pm[j] -= hj;
          mp[i] -= hi, mp[j] += hj;
          mm[i] -= hi, mm[j] -= hj;
          const double fd2 = (lib_value(m, t, g, X, pp) - lib_value(m, t, g, X, pm) -
                              lib_value(m, t, g, X, mp) + lib_value(m, t, g, X, mm)) /
                             (4 * hi * hj);
          CHECK(hess[i][j] == Approx(fd2).epsilon(1e-5).margin(1e-5 * scale));
          CHECK(hess[i][j] == hess[j][i]);
        }
      }
      ++checked;
    }
  }
  CHECK(checked == 300);
}

TEST_CASE("LineModel at the corners t = 0, 1 is the lib's line at k = 0, inf") {
  const Geometry g = default_geometry(Mode::FourPoint);
  const LineModel model(Mode::FourPoint, Tilt::Plus, g, 0.1, 0.4);
  for (double tk : {0.0, 1.0})
    for (double tq : {0.0, 1.0})
      CHECK(model.value(2.0, {tk, tq, g.friction.mu}) ==
            Approx(mode_line(Mode::FourPoint, Tilt::Plus, g,
                             {tk == 1 ? envtest::kInf : 0.0, tq == 1 ? envtest::kInf : 0.0})
                       .at(2.0))
                .epsilon(1e-13));
}

TEST_CASE("LineModel refuses a mode without two force groups") {
  const Geometry g = default_geometry(Mode::OnePoint);
  CHECK_THROWS_AS(LineModel(Mode::OnePoint, Tilt::Plus, g, 0.2, 0.4), InputError);
  CHECK_THROWS_AS(LineModel(Mode::ThreePointOuter, Tilt::Plus, g, 0.2, 0.2), InputError);
}
