#include "dualpeg/verify/numeric.hpp"

#include <fmt/format.h>

#include <cmath>
#include <map>
#include <random>

#include "dualpeg/errors.hpp"
#include "dualpeg/paper.hpp"

namespace dualpeg::verify {

using namespace GiNaC;

namespace {

struct Sample {
  Geometry g;
  double k, q;
  std::array<double, 8> vars() const {
    return {g.mu, g.l, g.r(), g.r1, g.r2, g.sp, k, q};
  }
};

std::vector<symbol> var_symbols() {
  const auto& s = symbols();
  return {s.mu, s.l, s.r, s.r1, s.r2, s.Sp, s.k, s.q};
}

std::vector<Sample> make_samples(Pegs pegs, long n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::vector<Sample> out;
  out.reserve(static_cast<std::size_t>(n));
  for (long i = 0; i < n; ++i) {
    Sample s;
    s.g.mu = 0.05 + 0.95 * U(rng);
    s.g.l = 0.1 + 39.9 * U(rng);
    s.g.r1 = 0.5 + 9.5 * U(rng);
    s.g.r2 = pegs == Pegs::Equal ? s.g.r1 : 0.5 + 9.5 * U(rng);
    s.g.sp = s.g.r1 + s.g.r2 + 50 * U(rng);
    s.g.sh = s.g.sp;
    s.k = std::pow(10.0, -2 + 4 * U(rng));
    s.q = std::pow(10.0, -2 + 4 * U(rng));
    out.push_back(s);
  }
  return out;
}

struct Stat {
  double max_abs = 0, max_rel = 0;
  void add(double got, double want) {
    const double a = std::abs(got - want);
    if (!std::isfinite(a)) {
      max_abs = max_rel = INFINITY;
      return;
    }
    max_abs = std::max(max_abs, a);
    if (std::abs(want) > 1e-12) max_rel = std::max(max_rel, a / std::abs(want));
  }
};

// The line (m, c) or the vertical X of a printed equation, in model terms.
struct LineForm {
  bool vertical = false;
  ex x, m, c;
};
LineForm line_of(const Equation& eq, Pegs pegs, const exmap& arms) {
  const auto& s = symbols();
  const ex e = (eq.lhs - eq.last()).subs(arms);
  LineForm out;
  if (!e.has(s.M)) {
    out.vertical = true;
    out.x = in_model_terms(lsolve(e == 0, s.Fx) / s.Fz, pegs);
    return out;
  }
  const ex M = lsolve(e == 0, s.M);
  const ex Y = in_model_terms(M.subs(s.Fx == s.X * s.Fz) / (s.r * s.Fz), pegs);
  out.m = normal(diff(Y, s.X));
  out.c = normal(Y.subs(s.X == 0));
  return out;
}

}  // namespace

std::vector<NumericResult> cross_check(const std::vector<SectionFile>& files,
                                       const CheckReport& report, long samples,
                                       std::uint64_t seed) {
  (void)report;
  const auto vars = var_symbols();
  const auto& s = symbols();
  std::vector<NumericResult> out;
  for (const auto& f : files) {
    if (!f.mode) continue;
    const Mode mode = *f.mode;
    const auto pts = make_samples(f.pegs, samples, seed);
    std::vector<SlidingLine> numeric;
    numeric.reserve(pts.size());
    for (const auto& p : pts) numeric.push_back(mode_line(mode, Tilt::Plus, p.g, {p.k, p.q}));
    const SymbolicLine model = model_line(f);
    const auto run = [&](NumericResult r, const ex& printed, const ex& derived, auto&& want,
                         auto&& transcribed) {
      const Compiled cp(in_model_terms(printed, f.pegs), vars);
      const Compiled cd(in_model_terms(derived, f.pegs), vars);
      Stat sp, sd, st;
      for (std::size_t i = 0; i < pts.size(); ++i) {
        const auto v = pts[i].vars();
        const double w = want(numeric[i], v);
        sp.add(cp(v.data()), w);
        sd.add(cd(v.data()), w);
        st.add(cp(v.data()), transcribed(pts[i]));
      }
      r.samples = static_cast<long>(pts.size());
      r.printed_max_abs = sp.max_abs;
      r.printed_max_rel = sp.max_rel;
      r.derived_max_abs = sd.max_abs;
      r.derived_max_rel = sd.max_rel;
      r.transcription_max_abs = st.max_abs;
      r.agrees = sp.max_rel <= 1e-9 && sp.max_abs <= 1e-9 * 1e3;
      out.push_back(r);
    };
    for (const auto& st : f.steps) {
      NumericResult base;
      base.id = st.id;
      base.section = f.section;
      if (st.kind == Kind::Consequence && st.closed_form) {
        const LineForm L = line_of(st.printed[0], f.pegs, {});
        const auto paper_line = [&](const Sample& p) {
          return paper::printed_line(mode, p.g, {p.k, p.q});
        };
        if (L.vertical) {
          base.quantity = "x";
          run(base, L.x, model.x, [](const SlidingLine& n, auto&) { return n.x; },
              [&](const Sample& p) { return paper_line(p).x; });
        } else {
          base.quantity = "slope";
          run(base, L.m, model.m, [](const SlidingLine& n, auto&) { return n.slope; },
              [&](const Sample& p) { return paper_line(p).slope; });
          base.quantity = "intercept";
          run(base, L.c, model.c, [](const SlidingLine& n, auto&) { return n.intercept; },
              [&](const Sample& p) { return paper_line(p).intercept; });
        }
      }
      const std::string name = st.kind == Kind::Definition ? to_text(st.printed[0].lhs) : "";
      if (st.kind == Kind::Definition && !st.minus_tilt &&
          (name == "alpha" || name == "beta" || name == "gamma" || name == "zeta")) {
        base.quantity = st.meaning;
        const double sg = st.sign;
        ex derived;
        std::function<double(const SlidingLine&, const std::array<double, 8>&)> want;
        if (st.meaning == "value") {
          const Compiled at(in_model_terms(st.at, f.pegs), vars);
          derived = st.sign * (model.m * st.at + model.c);
          want = [at, sg](const SlidingLine& n, const std::array<double, 8>& v) {
            return sg * n.at(at(v.data()));
          };
        } else if (st.meaning == "intercept") {
          derived = st.sign * model.c;
          want = [sg](const SlidingLine& n, auto&) { return sg * n.intercept; };
        } else {
          derived = st.sign * (-model.c / model.m);
          want = [sg](const SlidingLine& n, auto&) { return -sg * n.intercept / n.slope; };
        }
        const auto transcribed = [&](const Sample& p) {
          const auto gk = paper::printed_greek(mode, p.g, {p.k, p.q});
          if (name == "alpha") return gk.alpha;
          if (name == "beta") return gk.beta;
          if (name == "gamma") return gk.gamma;
          if (name == "zeta") return gk.zeta;
          return std::nan("");
        };
        run(base, st.printed[0].last(), derived, want, transcribed);
      }
    }
  }
  (void)s;
  return out;
}

}  // namespace dualpeg::verify
