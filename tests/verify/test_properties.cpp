// Property tests of the algebra the checker relies on (issue 11), on random
// rational expressions over the model's symbols (fixed seeds: reproducible):
//   parse(print(e)) == e, and printing is a fixed point;
//   substituting then simplifying == simplifying then substituting;
//   the readable printer's output parses back to the same expression;
//   the LaTeX reader reads GiNaC's own LaTeX of e back to e.
// Catch2 loops rather than RapidCheck (not installed by scripts/setup.sh):
// each property runs on 300 expressions; a failure prints the expression.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdlib>
#include <cmath>
#include <random>
#include <sstream>

#include "dualpeg/verify/expr.hpp"
#include "dualpeg/verify/latex.hpp"

using namespace dualpeg::verify;
using GiNaC::ex;

namespace {

class RandomExpr {
 public:
  explicit RandomExpr(unsigned seed) : rng_(seed) {}
  // An expression the derivation syntax allows (powers up to 8 once expanded).
  ex operator()() {
    for (;;) {
      const ex e = tree(4);
      const ex x = GiNaC::expand(GiNaC::normal(e));
      if (max_power(x) <= 8 && small_numbers(e) && small_numbers(x)) return e;
    }
  }

 private:
  // Rationals of at most 12 digits, as every reader requires.
  static bool small_numbers(const ex& e) {
    const GiNaC::numeric limit("1000000000000");
    for (auto it = e.preorder_begin(); it != e.preorder_end(); ++it)
      if (GiNaC::is_a<GiNaC::numeric>(*it)) {
        const auto& n = GiNaC::ex_to<GiNaC::numeric>(*it);
        if (GiNaC::abs(n.numer()) >= limit || n.denom() >= limit) return false;
      }
    return true;
  }
  static long max_power(const ex& e) {
    long most = 0;
    for (auto it = e.preorder_begin(); it != e.preorder_end(); ++it)
      if (GiNaC::is_a<GiNaC::power>(*it) && GiNaC::is_a<GiNaC::numeric>(it->op(1)))
        most = std::max(most, std::abs(GiNaC::ex_to<GiNaC::numeric>(it->op(1)).to_long()));
    return most;
  }
  ex tree(int depth) {
    const auto& s = symbols();
    const std::vector<GiNaC::symbol> leaves = {s.mu, s.l, s.r, s.Sp, s.k, s.q, s.f[0], s.Fx, declare_symbol("r_a", "r_a"), s.lambda};
    if (depth == 0 || pick(4) == 0) {
      if (pick(3) == 0) return GiNaC::numeric(pick(9) + 1, pick(3) + 1) * (pick(2) ? 1 : -1);
      return leaves[pick(leaves.size())];
    }
    switch (pick(5)) {
      case 0: return tree(depth - 1) + tree(depth - 1);
      case 1: return tree(depth - 1) - tree(depth - 1);
      case 2: return tree(depth - 1) * tree(depth - 1);
      case 3: {  // a denominator that is never zero: a positive sum
        return tree(depth - 1) / (leaves[pick(leaves.size())] + GiNaC::numeric(pick(3) + 1));
      }
      default: return pow(tree(depth - 1), static_cast<int>(pick(2)) + 2);
    }
  }

  std::size_t pick(std::size_t n) { return std::uniform_int_distribution<std::size_t>(0, n - 1)(rng_); }
  std::mt19937 rng_;
};

constexpr int kCases = 300;

}  // namespace

TEST_CASE("parse(print(e)) == e, and print is a fixed point") {
  RandomExpr gen(11);
  for (int i = 0; i < kCases; ++i) {
    const ex e = gen();
    const std::string t = to_text(e);
    INFO(t);
    const ex back = parse_expr(t, "property");
    CHECK(is_identically_zero(back - e));
    CHECK(to_text(back) == t);
  }
}

TEST_CASE("substituting then simplifying equals simplifying then substituting") {
  RandomExpr gen(12);
  const auto& s = symbols();
  for (int i = 0; i < kCases; ++i) {
    const ex e = gen();
    INFO(to_text(e));
    // A substitution of the kind the checker makes: λ = l/(2rμ), q → k + 1,
    // a force in terms of the wrench.
    const GiNaC::exmap m = {{s.lambda, s.l / (2 * s.r * s.mu)}, {s.q, s.k + 1},
                            {s.f[0], (s.Fz - s.mu * s.Fx) / (2 * s.mu)}};
    CHECK(is_identically_zero(GiNaC::normal(e.subs(m)) - GiNaC::normal(e).subs(m)));
  }
}

TEST_CASE("the readable printer's output parses back to the same expression") {
  RandomExpr gen(13);
  const auto& s = symbols();
  for (int i = 0; i < kCases; ++i) {
    const ex e = gen();
    INFO(to_text(e));
    const ex shown = pretty(e, GiNaC::lst{s.Fx, s.f[0]});
    const ex back = parse_expr(to_text(shown), "property");
    CHECK(is_identically_zero(back - e));
  }
}

TEST_CASE("the LaTeX reader reads GiNaC's LaTeX of random expressions") {
  RandomExpr gen(14);
  const auto& s = symbols();
  for (int i = 0; i < kCases; ++i) {
    const ex e = gen();
    std::ostringstream os;
    os << GiNaC::latex << e;
    INFO(os.str());
    const LatexReading r = read_latex("Y = " + os.str(), "property");
    REQUIRE(r.equations.size() == 1);
    CHECK(is_identically_zero(r.equations[0].lhs - s.Y));
    CHECK(is_identically_zero(r.equations[0].last() - e));
    // and the checker's own LaTeX printer too
    const LatexReading ours = read_latex("Y = " + to_latex(e), "property");
    CHECK(is_identically_zero(ours.equations[0].last() - e));
  }
}

TEST_CASE("the one compiler: a point, a block and GiNaC's evalf agree") {
  // Compiled (evaluate.hpp) against GiNaC's own arbitrary-precision evaluation,
  // on random expressions and on sin/cos of them, at random positive points.
  RandomExpr gen(23);
  const auto& s = symbols();
  const std::vector<GiNaC::symbol> vars = {s.mu, s.l, s.r, s.Sp, s.k, s.q, s.f[0], s.Fx, declare_symbol("r_a", "r_a"), s.lambda};
  std::mt19937 rng(29);
  std::uniform_real_distribution<double> U(0.5, 2.0);
  for (int i = 0; i < kCases; ++i) {
    const ex base = gen();
    const ex e = i % 3 == 0 ? GiNaC::sin(base) + GiNaC::cos(base) * s.l : base;
    INFO(to_text(e));
    const Compiled f(e, vars);
    std::vector<Compiled::Column> cols(vars.size());
    std::vector<double> out(4);
    std::vector<std::vector<double>> points(4, std::vector<double>(vars.size()));
    for (std::size_t j = 0; j < 4; ++j)
      for (std::size_t v = 0; v < vars.size(); ++v) cols[v][j] = points[j][v] = U(rng);
    f.eval(cols.data(), 4, out.data());
    for (std::size_t j = 0; j < 4; ++j) {
      GiNaC::exmap at;
      for (std::size_t v = 0; v < vars.size(); ++v) at[vars[v]] = points[j][v];
      const ex want = GiNaC::evalf(e.subs(at));
      if (!GiNaC::is_a<GiNaC::numeric>(want)) continue;
      const double w = GiNaC::ex_to<GiNaC::numeric>(want).to_double();
      if (!std::isfinite(w)) continue;
      CHECK(f(points[j].data()) == Approx(w).epsilon(1e-9).margin(1e-9));
      CHECK(out[j] == f(points[j].data()));  // block and point: the same operations
    }
  }
}

// A product kept as written (hold: GiNaC does not re-sort or re-sign it), as
// another run's hash order may have left it.
ex held_mul(const GiNaC::exvector& factors) { return GiNaC::mul(factors).hold(); }

TEST_CASE("the one compiler: the value does not depend on where GiNaC keeps a sum's sign") {
  // GiNaC keeps (a − d)·b·c or −(d − a)·b·c, a − b + c or −(b − a − c), as its
  // hash order falls, and that order moves with the library's load address:
  // `verify`'s round-off figures changed from run to run. Both forms must give
  // the same double bit for bit (IEEE rounding is symmetric in sign, so only
  // the order of the operations can tell them apart).
  const auto& s = symbols();
  const GiNaC::symbol &a = s.mu, &b = s.l, &c = s.r, &d = s.Sp, &x = s.k;
  const std::vector<GiNaC::symbol> vars = {a, b, c, d, x};
  const std::vector<std::pair<ex, ex>> forms = {
      {held_mul({a - d, b, c}), held_mul({ex(-1), d - a, b, c})},
      {held_mul({a - b + c * d, x, b}), held_mul({ex(-1), b - a - c * d, x, b})},
  };
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> U(0.1, 10.0);
  for (const auto& [one, other] : forms) {
    INFO(to_text(one));
    REQUIRE(GiNaC::normal(one - other).is_zero());
    REQUIRE_FALSE(one.is_equal(other));  // GiNaC keeps the two forms apart: the case is real
    const Compiled f(one, vars), g(other, vars);
    for (int i = 0; i < 2000; ++i) {
      std::array<double, 5> p{};
      for (double& v : p) v = U(rng);
      REQUIRE(f(p.data()) == g(p.data()));
    }
  }
}
