#include "dualpeg/verify/numeric.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <random>
#include <thread>

#include "dualpeg/equilibrium.hpp"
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

// Sample i comes from block i / kBlock, each block with its own generator
// seeded from (seed, block): the samples (and the result) do not depend on the
// number of threads, and blocks can be drawn in parallel.
constexpr std::size_t kBlock = 1 << 16;

Sample draw(std::mt19937_64& rng, Pegs pegs) {
  std::uniform_real_distribution<double> U(0.0, 1.0);
  Sample s;
  s.g.mu = 0.05 + 0.95 * U(rng);
  s.g.l = 0.1 + 39.9 * U(rng);
  s.g.r1 = 0.5 + 9.5 * U(rng);
  s.g.r2 = pegs == Pegs::Equal ? s.g.r1 : 0.5 + 9.5 * U(rng);
  s.g.sp = s.g.r1 + s.g.r2 + 50 * U(rng);
  s.g.sh = s.g.sp;
  s.k = std::pow(10.0, -2 + 4 * U(rng));
  s.q = std::pow(10.0, -2 + 4 * U(rng));
  return s;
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

// A GiNaC expression as a flat program evaluated on a block of samples at a
// time: each operation runs over the whole block, so the interpretation costs
// little per sample (verify::Compiled, a tree of closures, costs ~100 ns per
// sample and expression, most of the 10^6-geometry check). Same operations as
// Compiled: sums, products, integer and real powers, numbers.
class BatchExpr {
 public:
  static constexpr std::size_t kWidth = 128;  // samples per block
  using Columns = std::array<std::array<double, kWidth>, 8>;  // var_symbols() order

  BatchExpr(const ex& e, const std::vector<symbol>& vars) : vars_(vars) { compile(e); }

  // out[j] = the expression at sample j of `cols`, j < n.
  void eval(const Columns& cols, std::size_t n, double* out) const {
    thread_local std::vector<std::array<double, kWidth>> reg;
    if (reg.size() < ops_.size()) reg.resize(ops_.size());
    for (std::size_t i = 0; i < ops_.size(); ++i) {
      const Op& o = ops_[i];
      double* y = reg[i].data();
      const double* a = o.a >= 0 ? reg[static_cast<std::size_t>(o.a)].data() : nullptr;
      const double* b = o.b >= 0 ? reg[static_cast<std::size_t>(o.b)].data() : nullptr;
      switch (o.kind) {
        case Op::Const: std::fill(y, y + n, o.c); break;
        case Op::Var: std::copy_n(cols[static_cast<std::size_t>(o.var)].data(), n, y); break;
        case Op::Add: for (std::size_t j = 0; j < n; ++j) y[j] = a[j] + b[j]; break;
        case Op::Mul: for (std::size_t j = 0; j < n; ++j) y[j] = a[j] * b[j]; break;
        case Op::Inv: for (std::size_t j = 0; j < n; ++j) y[j] = 1.0 / a[j]; break;
        case Op::Square: for (std::size_t j = 0; j < n; ++j) y[j] = a[j] * a[j]; break;
        case Op::PowInt:
          for (std::size_t j = 0; j < n; ++j) y[j] = std::pow(a[j], static_cast<int>(o.c));
          break;
        case Op::Pow: for (std::size_t j = 0; j < n; ++j) y[j] = std::pow(a[j], b[j]); break;
      }
    }
    std::copy_n(reg[ops_.size() - 1].data(), n, out);
  }

 private:
  struct Op {
    enum Kind { Const, Var, Add, Mul, Inv, Square, PowInt, Pow } kind;
    int a = -1, b = -1, var = -1;
    double c = 0;
  };
  std::vector<symbol> vars_;
  std::vector<Op> ops_;

  int push(Op o) {
    ops_.push_back(o);
    return static_cast<int>(ops_.size()) - 1;
  }
  int compile(const ex& e) {
    if (is_a<numeric>(e)) {
      const numeric& v = ex_to<numeric>(e);
      if (!v.is_real()) throw SolverError("cannot evaluate a complex number: " + to_text(e));
      return push({Op::Const, -1, -1, -1, v.to_double()});
    }
    if (is_a<symbol>(e)) {
      for (std::size_t i = 0; i < vars_.size(); ++i)
        if (e.is_equal(vars_[i])) return push({Op::Var, -1, -1, static_cast<int>(i)});
      throw SolverError("no value for the symbol " + to_text(e));
    }
    if (is_a<add>(e) || is_a<mul>(e)) {
      const auto kind = is_a<add>(e) ? Op::Add : Op::Mul;
      int acc = compile(e.op(0));
      for (std::size_t i = 1; i < e.nops(); ++i) acc = push({kind, acc, compile(e.op(i))});
      return acc;
    }
    if (is_a<power>(e)) {
      const int base = compile(e.op(0));
      const ex& p = e.op(1);
      if (is_a<numeric>(p) && ex_to<numeric>(p).is_integer()) {
        const int n = ex_to<numeric>(p).to_int();
        if (n == -1) return push({Op::Inv, base});
        if (n == 2) return push({Op::Square, base});
        return push({Op::PowInt, base, -1, -1, static_cast<double>(n)});
      }
      return push({Op::Pow, base, compile(p)});
    }
    throw SolverError("cannot compile the expression " + to_text(e));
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

using Want = std::function<double(const SlidingLine&, const std::array<double, 8>&)>;
using Transcribed = std::function<double(std::size_t)>;  // of sample i

// Samples of one kind of pegs, drawn once and shared by the sections.
std::vector<Sample> make_samples(Pegs pegs, long n, std::uint64_t seed, int threads) {
  std::vector<Sample> out(static_cast<std::size_t>(std::max(0L, n)));
  const std::size_t blocks = (out.size() + kBlock - 1) / kBlock;
  parallel_chunks(blocks, threads, [&](std::size_t b0, std::size_t b1, int) {
    for (std::size_t b = b0; b < b1; ++b) {
      std::seed_seq seq{seed, static_cast<std::uint64_t>(b)};
      std::mt19937_64 rng(seq);
      for (std::size_t i = b * kBlock; i < std::min(out.size(), (b + 1) * kBlock); ++i)
        out[i] = draw(rng, pegs);
    }
  });
  return out;
}

// lib's mode_line (equilibrium.cpp: place the mode's contacts, build the
// EquilibriumSystem, its sliding line) for many samples, with the contacts
// listed once and placed on the stack; the samples are valid by construction,
// so the per-call validate(g) is left out.
void model_lines(Mode m, Tilt t, const std::vector<Sample>& pts, std::vector<SlidingLine>& out,
                 int threads) {
  const auto contacts = mode_contacts(m, t);
  out.resize(pts.size());
  parallel_chunks(pts.size(), threads, [&](std::size_t b, std::size_t e, int) {
    std::array<PlacedContact, 8> placed;
    for (std::size_t i = b; i < e; ++i) {
      for (std::size_t c = 0; c < contacts.size(); ++c) placed[c] = place(contacts[c], pts[i].g);
      out[i] = EquilibriumSystem(std::span(placed.data(), contacts.size()), pts[i].g.mu,
                                 {pts[i].k, pts[i].q})
                   .sliding_line(pts[i].g.r());
    }
  });
}

}  // namespace

std::vector<NumericResult> cross_check(const std::vector<SectionFile>& files,
                                       const CheckReport& report, long samples,
                                       std::uint64_t seed, int threads) {
  (void)report;
  threads = std::max(1, threads);
  const auto vars = var_symbols();
  std::map<Pegs, std::vector<Sample>> samples_of;
  std::vector<NumericResult> out;
  for (const auto& f : files) {
    if (!f.mode) continue;
    const Mode mode = *f.mode;
    if (!samples_of.contains(f.pegs)) samples_of[f.pegs] = make_samples(f.pegs, samples, seed, threads);
    const auto& pts = samples_of[f.pegs];
    // The numeric model's lines of both tilts ("−" only when a step needs it).
    bool needs_minus = false;
    for (const auto& st : f.steps) needs_minus = needs_minus || st.minus_tilt;
    std::vector<SlidingLine> plus, minus;
    model_lines(mode, Tilt::Plus, pts, plus, threads);
    if (needs_minus) model_lines(mode, Tilt::Minus, pts, minus, threads);
    const SymbolicLine model = model_line(f);
    const SymbolicLine model_minus = needs_minus ? model_line(f, true) : SymbolicLine{};
    // One quantity: the print, the checker's derived form and paper.hpp's
    // transcription of the print, each against the numeric model.
    const auto run = [&](NumericResult r, const ex& printed, const ex& derived, bool minus_tilt,
                         const Want& want, const Transcribed& transcribed) {
      const BatchExpr cp(in_model_terms(printed, f.pegs), vars);
      const BatchExpr cd(in_model_terms(derived, f.pegs), vars);
      const auto& lines = minus_tilt ? minus : plus;
      std::vector<Stat> sp(static_cast<std::size_t>(threads)), sd(sp), st(sp);
      parallel_chunks(pts.size(), threads, [&](std::size_t b, std::size_t e, int c) {
        const auto ci = static_cast<std::size_t>(c);
        BatchExpr::Columns cols;
        std::array<double, BatchExpr::kWidth> p, d;
        for (std::size_t i0 = b; i0 < e; i0 += BatchExpr::kWidth) {
          const std::size_t n = std::min(BatchExpr::kWidth, e - i0);
          for (std::size_t j = 0; j < n; ++j) {
            const auto v = pts[i0 + j].vars();
            for (std::size_t k = 0; k < v.size(); ++k) cols[k][j] = v[k];
          }
          cp.eval(cols, n, p.data());
          cd.eval(cols, n, d.data());
          for (std::size_t j = 0; j < n; ++j) {
            const std::size_t i = i0 + j;
            const double w = want(lines[i], pts[i].vars());
            sp[ci].add(p[j], w);
            sd[ci].add(d[j], w);
            st[ci].add(p[j], transcribed(i));
          }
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
    // paper.hpp's transcription of the print, once per sample.
    bool needs_greek = false;
    for (const auto& st : f.steps)
      if (st.kind == Kind::Definition && !st.minus_tilt) {
        const std::string n = to_text(st.printed[0].lhs);
        needs_greek = needs_greek || n == "alpha" || n == "beta" || n == "gamma" || n == "zeta";
      }
    std::vector<paper::PrintedLine> printed_lines(pts.size());
    std::vector<paper::Greek> greeks(needs_greek ? pts.size() : 0);
    parallel_chunks(pts.size(), threads, [&](std::size_t b, std::size_t e, int) {
      for (std::size_t i = b; i < e; ++i) {
        printed_lines[i] = paper::printed_line(mode, pts[i].g, {pts[i].k, pts[i].q});
        if (needs_greek) greeks[i] = paper::printed_greek(mode, pts[i].g, {pts[i].k, pts[i].q});
      }
    });
    for (const auto& st : f.steps) {
      NumericResult base;
      base.id = st.id;
      base.section = f.section;
      if (st.kind == Kind::Consequence && st.closed_form) {
        const LineForm L = line_of(st.printed[0], f.pegs, {});
        if (L.vertical) {
          base.quantity = "x";
          run(base, L.x, model.x, false, [](const SlidingLine& n, auto&) { return n.x; },
              [&](std::size_t i) { return printed_lines[i].x; });
        } else {
          base.quantity = "slope";
          run(base, L.m, model.m, false, [](const SlidingLine& n, auto&) { return n.slope; },
              [&](std::size_t i) { return printed_lines[i].slope; });
          base.quantity = "intercept";
          run(base, L.c, model.c, false, [](const SlidingLine& n, auto&) { return n.intercept; },
              [&](std::size_t i) { return printed_lines[i].intercept; });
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
        transcribed = [&, of_print](std::size_t i) {
          return of_print(paper::printed_other_tilt(printed_lines[i]), pts[i]);
        };
      } else {
        const auto member = name == "alpha"  ? &paper::Greek::alpha
                            : name == "beta"  ? &paper::Greek::beta
                            : name == "gamma" ? &paper::Greek::gamma
                                              : &paper::Greek::zeta;
        transcribed = [&, member](std::size_t i) { return greeks[i].*member; };
      }
      run(base, st.printed[0].last(), derived, st.minus_tilt, want, transcribed);
    }
  }
  return out;
}

}  // namespace dualpeg::verify
