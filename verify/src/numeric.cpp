#include "dualpeg/verify/numeric.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <thread>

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

// Drawn in one sequence, so the samples (and the result) do not depend on the
// number of threads.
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
  void merge(const Stat& o) {
    max_abs = std::max(max_abs, o.max_abs);
    max_rel = std::max(max_rel, o.max_rel);
  }
};

// Calls body(begin, end, chunk) on `threads` contiguous chunks of [0, n), one
// thread per chunk (the calling thread takes the first).
void parallel_chunks(std::size_t n, int threads,
                     const std::function<void(std::size_t, std::size_t, int)>& body) {
  const int t = std::max(1, std::min<int>(threads, static_cast<int>(std::max<std::size_t>(n, 1))));
  const auto bound = [&](int c) { return n * static_cast<std::size_t>(c) / static_cast<std::size_t>(t); };
  std::vector<std::jthread> pool;
  for (int c = 1; c < t; ++c) pool.emplace_back([&, c] { body(bound(c), bound(c + 1), c); });
  body(0, bound(1), 0);
}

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

using Want = std::function<double(const SlidingLine&, const std::array<double, 8>&)>;
using Transcribed = std::function<double(const Sample&)>;

}  // namespace

std::vector<NumericResult> cross_check(const std::vector<SectionFile>& files,
                                       const CheckReport& report, long samples,
                                       std::uint64_t seed, int threads) {
  (void)report;
  const auto vars = var_symbols();
  std::vector<NumericResult> out;
  for (const auto& f : files) {
    if (!f.mode) continue;
    const Mode mode = *f.mode;
    const auto pts = make_samples(f.pegs, samples, seed);
    // The numeric model's lines of both tilts ("−" only when a step needs it).
    bool needs_minus = false;
    for (const auto& st : f.steps) needs_minus = needs_minus || st.minus_tilt;
    std::vector<SlidingLine> plus(pts.size()), minus(needs_minus ? pts.size() : 0);
    parallel_chunks(pts.size(), threads, [&](std::size_t b, std::size_t e, int) {
      for (std::size_t i = b; i < e; ++i) {
        plus[i] = mode_line(mode, Tilt::Plus, pts[i].g, {pts[i].k, pts[i].q});
        if (needs_minus) minus[i] = mode_line(mode, Tilt::Minus, pts[i].g, {pts[i].k, pts[i].q});
      }
    });
    const SymbolicLine model = model_line(f);
    const SymbolicLine model_minus = needs_minus ? model_line(f, true) : SymbolicLine{};
    // One quantity: the print, the checker's derived form and paper.hpp's
    // transcription of the print, each against the numeric model.
    const auto run = [&](NumericResult r, const ex& printed, const ex& derived, bool minus_tilt,
                         const Want& want, const Transcribed& transcribed) {
      const Compiled cp(in_model_terms(printed, f.pegs), vars);
      const Compiled cd(in_model_terms(derived, f.pegs), vars);
      const auto& lines = minus_tilt ? minus : plus;
      const int t = std::max(1, threads);
      std::vector<Stat> sp(static_cast<std::size_t>(t)), sd(sp), st(sp);
      parallel_chunks(pts.size(), t, [&](std::size_t b, std::size_t e, int c) {
        const auto ci = static_cast<std::size_t>(c);
        for (std::size_t i = b; i < e; ++i) {
          const auto v = pts[i].vars();
          const double w = want(lines[i], v), p = cp(v.data());
          sp[ci].add(p, w);
          sd[ci].add(cd(v.data()), w);
          st[ci].add(p, transcribed(pts[i]));
        }
      });
      for (std::size_t c = 1; c < sp.size(); ++c) sp[0].merge(sp[c]), sd[0].merge(sd[c]), st[0].merge(st[c]);
      r.samples = static_cast<long>(pts.size());
      r.printed_max_abs = sp[0].max_abs;
      r.printed_max_rel = sp[0].max_rel;
      r.derived_max_abs = sd[0].max_abs;
      r.derived_max_rel = sd[0].max_rel;
      r.transcription_max_abs = st[0].max_abs;
      r.agrees = sp[0].max_rel <= 1e-9 && sp[0].max_abs <= 1e-9 * 1e3;
      out.push_back(r);
    };
    const auto paper_line = [mode](const Sample& p) {
      return paper::printed_line(mode, p.g, {p.k, p.q});
    };
    for (const auto& st : f.steps) {
      NumericResult base;
      base.id = st.id;
      base.section = f.section;
      if (st.kind == Kind::Consequence && st.closed_form) {
        const LineForm L = line_of(st.printed[0], f.pegs, {});
        if (L.vertical) {
          base.quantity = "x";
          run(base, L.x, model.x, false, [](const SlidingLine& n, auto&) { return n.x; },
              [&](const Sample& p) { return paper_line(p).x; });
        } else {
          base.quantity = "slope";
          run(base, L.m, model.m, false, [](const SlidingLine& n, auto&) { return n.slope; },
              [&](const Sample& p) { return paper_line(p).slope; });
          base.quantity = "intercept";
          run(base, L.c, model.c, false, [](const SlidingLine& n, auto&) { return n.intercept; },
              [&](const Sample& p) { return paper_line(p).intercept; });
        }
      }
      if (st.kind != Kind::Definition) continue;
      const std::string name = to_text(st.printed[0].lhs);
      const bool greek = name == "alpha" || name == "beta" || name == "gamma" || name == "zeta";
      // α … ζ of the "+" line; and the other tilt's line quantity (§2.2: c = −λ),
      // against the numeric "−" line and paper.hpp's rule printed_other_tilt.
      if (!greek && !st.minus_tilt) continue;
      if (st.meaning != "value" && st.meaning != "intercept" && st.meaning != "x-crossing")
        continue;
      base.quantity = st.meaning;
      const double sg = st.sign;
      const SymbolicLine& L = st.minus_tilt ? model_minus : model;
      ex derived;
      Want want;
      std::function<double(const paper::PrintedLine&, const Sample&)> of_print;
      if (st.meaning == "value") {
        const Compiled at(in_model_terms(st.at, f.pegs), vars);
        derived = st.sign * (L.m * st.at + L.c);
        want = [at, sg](const SlidingLine& n, const std::array<double, 8>& v) {
          return sg * n.at(at(v.data()));
        };
        of_print = [at, sg](const paper::PrintedLine& pl, const Sample& p) {
          return sg * (pl.slope * at(p.vars().data()) + pl.intercept);
        };
      } else if (st.meaning == "intercept") {
        derived = st.sign * L.c;
        want = [sg](const SlidingLine& n, auto&) { return sg * n.intercept; };
        of_print = [sg](const paper::PrintedLine& pl, const Sample&) { return sg * pl.intercept; };
      } else {
        derived = st.sign * (-L.c / L.m);
        want = [sg](const SlidingLine& n, auto&) { return -sg * n.intercept / n.slope; };
        of_print = [sg](const paper::PrintedLine& pl, const Sample&) {
          return -sg * pl.intercept / pl.slope;
        };
      }
      Transcribed transcribed;
      if (st.minus_tilt) {
        transcribed = [&, of_print](const Sample& p) {
          return of_print(paper::printed_other_tilt(paper_line(p)), p);
        };
      } else {
        transcribed = [&](const Sample& p) {
          const auto gk = paper::printed_greek(mode, p.g, {p.k, p.q});
          if (name == "alpha") return gk.alpha;
          if (name == "beta") return gk.beta;
          if (name == "gamma") return gk.gamma;
          return gk.zeta;
        };
      }
      run(base, st.printed[0].last(), derived, st.minus_tilt, want, transcribed);
    }
  }
  return out;
}

}  // namespace dualpeg::verify
