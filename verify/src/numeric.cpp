#include "dualpeg/verify/numeric.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <functional>
#include <map>
#include <optional>
#include <random>
#include <thread>

#include "dualpeg/cancel.hpp"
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
    return {g.friction.mu, g.l, g.r(), g.r1, g.r2, g.sp, k, q};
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
  s.g.friction.mu = 0.05 + 0.95 * U(rng);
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
  long beyond_round_off = 0;  // samples where the print misses the model (see add_print)
  // A print disagrees at a sample when it misses the model by more than
  // 1e-9·(1 + |model|) AND by more than 1000× the checker's own (exact) form
  // misses it there — that form's miss is the sample's floating-point noise,
  // large on ill-conditioned geometries (β where the slope is near zero).
  void add_print(double got, double want, double derived) {
    add(got, want);
    const double miss = std::abs(got - want);
    if (!(miss <= std::max(1e-9 * (1 + std::abs(want)), 1e3 * std::abs(derived - want))))
      ++beyond_round_off;
  }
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
    beyond_round_off += o.beyond_round_off;
  }
};

// Calls body(begin, end, chunk) on `threads` contiguous chunks of [0, n), one
// thread per chunk (the calling thread takes the first). The workers join the
// caller's cancellation (cancel.hpp): a Cancelled in a worker ends its chunk
// (an exception must not leave a thread); the caller's own poll throws it on.
void parallel_chunks(std::size_t n, int threads,
                     const std::function<void(std::size_t, std::size_t, int)>& body) {
  const int t = std::max(1, std::min<int>(threads, static_cast<int>(std::max<std::size_t>(n, 1))));
  const auto bound = [&](int c) { return n * static_cast<std::size_t>(c) / static_cast<std::size_t>(t); };
  CancelState* const cancel = CancelScope::current();
  std::atomic<int> running{t - 1};
  std::vector<std::jthread> pool;
  for (int c = 1; c < t; ++c)
    pool.emplace_back([&, c] {
      const CancelJoin join(cancel);
      try {
        body(bound(c), bound(c + 1), c);
      } catch (const Cancelled&) {
      }
      running.fetch_sub(1);
    });
  body(0, bound(1), 0);
  // The caller's chunk may end first: it keeps polling while the workers run,
  // so a stop asked for meanwhile reaches them (and the caller) at once.
  while (cancel && running.load() > 0) {
    poll_cancel();
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

// The closed forms run through the one expression compiler (evaluate.hpp) a
// block of samples at a time: each operation runs over the whole block, so
// the interpretation costs little per sample.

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

// What one sample gives: its variables, the numeric model's lines and paper.hpp's
// transcription of the print.
struct Evaluated {
  std::array<double, 8> v;
  SlidingLine plus, minus;
  paper::PrintedLine printed;
  paper::Greek greek;
};
using Want = std::function<double(const Evaluated&)>;  // from the numeric model
using Transcribed = std::function<double(const Evaluated&)>;  // from paper.hpp

// One compared quantity: the print, the checker's derived form and paper.hpp's
// transcription of the print, each against the numeric model.
struct Quantity {
  NumericResult result;
  Compiled printed, derived;
  Want want;
  Transcribed transcribed;
};

// Samples of one kind of pegs, drawn once and shared by the sections.
std::vector<Sample> make_samples(Pegs pegs, long n, std::uint64_t seed, int threads) {
  std::vector<Sample> out(static_cast<std::size_t>(std::max(0L, n)));
  const std::size_t blocks = (out.size() + kBlock - 1) / kBlock;
  parallel_chunks(blocks, threads, [&](std::size_t b0, std::size_t b1, int) {
    for (std::size_t b = b0; b < b1; ++b) {
      poll_cancel();
      std::seed_seq seq{seed, static_cast<std::uint64_t>(b)};
      std::mt19937_64 rng(seq);
      for (std::size_t i = b * kBlock; i < std::min(out.size(), (b + 1) * kBlock); ++i)
        out[i] = draw(rng, pegs);
    }
  });
  return out;
}

// lib's mode_line (equilibrium.cpp: place the mode's contacts, build the
// EquilibriumSystem, its sliding line) with the contacts listed once and
// placed on the stack; the samples are valid by construction, so the per-call
// validate(g) is left out.
SlidingLine model_line_of(const std::vector<Contact>& contacts, const Sample& s) {
  std::array<PlacedContact, 8> placed;
  for (std::size_t c = 0; c < contacts.size(); ++c) placed[c] = place(contacts[c], s.g);
  return EquilibriumSystem(std::span(placed.data(), contacts.size()), s.g.friction.mu, {s.k, s.q})
      .sliding_line(s.g.r());
}

// The quantities of one section file (closed-form lines, α … ζ, the other
// tilt's line quantities), built from its steps.
std::vector<Quantity> quantities(const SectionFile& f, bool& needs_greek) {
  const auto vars = var_symbols();
  const SymbolicLine model = model_line(f);
  std::optional<SymbolicLine> model_minus;
  std::vector<Quantity> out;
  const auto add = [&](NumericResult r, const ex& printed, const ex& derived, Want want,
                       Transcribed transcribed) {
    out.push_back({std::move(r), Compiled(in_model_terms(printed, f.pegs), vars),
                   Compiled(in_model_terms(derived, f.pegs), vars), std::move(want),
                   std::move(transcribed)});
  };
  needs_greek = false;
  for (const auto& st : f.steps) {
    NumericResult base;
    base.id = st.id;
    base.section = f.section;
    if (const auto* c = std::get_if<Step::Consequence>(&st.body); c && c->closed_form) {
      const LineForm L = line_of(st.printed[0], f.pegs, {});
      if (L.vertical) {
        base.quantity = std::string("x");  // not = "x": GCC 12 -Wrestrict false positive (bug 105329)
        add(base, L.x, model.x, [](const Evaluated& e) { return e.plus.x; },
            [](const Evaluated& e) { return e.printed.x; });
      } else {
        base.quantity = "slope";
        add(base, L.m, model.m, [](const Evaluated& e) { return e.plus.slope; },
            [](const Evaluated& e) { return e.printed.slope; });
        base.quantity = "intercept";
        add(base, L.c, model.c, [](const Evaluated& e) { return e.plus.intercept; },
            [](const Evaluated& e) { return e.printed.intercept; });
      }
    }
    const auto* def = std::get_if<Step::Definition>(&st.body);
    if (!def) continue;
    const Step::Definition& d = *def;
    const std::string name = to_text(st.printed[0].lhs);
    const bool greek = name == "alpha" || name == "beta" || name == "gamma" || name == "zeta";
    // α … ζ of the "+" line; and the other tilt's line quantities (§2.2: c = −λ)
    // against the numeric "−" line and paper.hpp's rule printed_other_tilt.
    if (!greek && !d.minus_tilt) continue;
    if (d.meaning != Meaning::Value && d.meaning != Meaning::Intercept &&
        d.meaning != Meaning::XCrossing)
      continue;
    base.quantity = std::string(meaning_name(d.meaning));
    if (d.minus_tilt && !model_minus) model_minus = model_line(f, true);
    const SymbolicLine& L = d.minus_tilt ? *model_minus : model;
    const bool minus = d.minus_tilt;
    // The quantity of a line (m, c) in the step's meaning.
    std::function<double(double, double, const std::array<double, 8>&)> of;
    ex derived;
    const double sg = d.sign;
    if (d.meaning == Meaning::Value) {
      const Compiled at(in_model_terms(d.at, f.pegs), vars);
      derived = d.sign * (L.m * d.at + L.c);
      of = [at, sg](double m, double c, const std::array<double, 8>& v) {
        return sg * (m * at(v.data()) + c);
      };
    } else if (d.meaning == Meaning::Intercept) {
      derived = d.sign * L.c;
      of = [sg](double, double c, const std::array<double, 8>&) { return sg * c; };
    } else {
      derived = d.sign * (-L.c / L.m);
      of = [sg](double m, double c, const std::array<double, 8>&) { return -sg * c / m; };
    }
    const Want want = [of, minus](const Evaluated& e) {
      const SlidingLine& n = minus ? e.minus : e.plus;
      return of(n.slope, n.intercept, e.v);
    };
    Transcribed transcribed;
    if (minus) {
      transcribed = [of](const Evaluated& e) {
        const auto pl = paper::printed_other_tilt(e.printed);
        return of(pl.slope, pl.intercept, e.v);
      };
    } else {
      needs_greek = true;
      const auto member = name == "alpha"  ? &paper::Greek::alpha
                          : name == "beta"  ? &paper::Greek::beta
                          : name == "gamma" ? &paper::Greek::gamma
                                            : &paper::Greek::zeta;
      transcribed = [member](const Evaluated& e) { return e.greek.*member; };
    }
    add(base, st.printed[0].last(), derived, want, transcribed);
  }
  return out;
}

}  // namespace

std::vector<NumericResult> cross_check(const std::vector<SectionFile>& files,
                                       const CheckReport& report, long samples,
                                       std::uint64_t seed, int threads) {
  (void)report;
  threads = std::max(1, threads);
  std::map<Pegs, std::vector<Sample>> samples_of;
  std::vector<NumericResult> out;
  for (const auto& f : files) {
    if (!f.mode) continue;
    const Mode mode = *f.mode;
    if (!samples_of.contains(f.pegs))
      samples_of[f.pegs] = make_samples(f.pegs, samples, seed, threads);
    const auto& pts = samples_of[f.pegs];
    bool needs_greek = false;
    const std::vector<Quantity> qs = quantities(f, needs_greek);
    bool needs_minus = false;
    for (const auto& st : f.steps)
      if (const auto* d = std::get_if<Step::Definition>(&st.body))
        needs_minus = needs_minus || d->minus_tilt;
    const auto plus_contacts = mode_contacts(mode, Tilt::Plus);
    const auto minus_contacts = mode_contacts(mode, Tilt::Minus);
    // One pass over the samples, a block at a time, every quantity per block
    // (the block stays in cache). Stats per thread and quantity: printed,
    // derived, transcription.
    const auto T = static_cast<std::size_t>(threads);
    std::vector<std::array<Stat, 3>> stats(T * qs.size());
    parallel_chunks(pts.size(), threads, [&](std::size_t b, std::size_t e, int c) {
      constexpr std::size_t W = Compiled::kBlock;
      std::array<Compiled::Column, 8> cols;  // var_symbols() order
      std::vector<Evaluated> ev(W);
      std::array<double, W> p, d;
      for (std::size_t i0 = b; i0 < e; i0 += W) {
        poll_cancel();
        const std::size_t n = std::min(W, e - i0);
        for (std::size_t j = 0; j < n; ++j) {
          const Sample& s = pts[i0 + j];
          Evaluated& x = ev[j];
          x.v = s.vars();
          for (std::size_t k = 0; k < x.v.size(); ++k) cols[k][j] = x.v[k];
          x.plus = model_line_of(plus_contacts, s);
          if (needs_minus) x.minus = model_line_of(minus_contacts, s);
          x.printed = paper::printed_line(mode, s.g, {s.k, s.q});
          if (needs_greek) x.greek = paper::printed_greek(mode, s.g, {s.k, s.q});
        }
        for (std::size_t qi = 0; qi < qs.size(); ++qi) {
          const Quantity& q = qs[qi];
          auto& st = stats[static_cast<std::size_t>(c) * qs.size() + qi];
          q.printed.eval(cols.data(), n, p.data());
          q.derived.eval(cols.data(), n, d.data());
          for (std::size_t j = 0; j < n; ++j) {
            const double w = q.want(ev[j]);
            st[0].add_print(p[j], w, d[j]);
            st[1].add(d[j], w);
            st[2].add(p[j], q.transcribed(ev[j]));
          }
        }
      }
    });
    for (std::size_t qi = 0; qi < qs.size(); ++qi) {
      std::array<Stat, 3> all;
      for (std::size_t t = 0; t < T; ++t)
        for (int k = 0; k < 3; ++k) all[k].merge(stats[t * qs.size() + qi][k]);
      NumericResult r = qs[qi].result;
      r.samples = static_cast<long>(pts.size());
      r.printed_max_abs = all[0].max_abs;
      r.printed_max_rel = all[0].max_rel;
      r.derived_max_abs = all[1].max_abs;
      r.derived_max_rel = all[1].max_rel;
      r.transcription_max_abs = all[2].max_abs;
      r.disagreeing_samples = all[0].beyond_round_off;
      r.agrees = r.disagreeing_samples == 0;
      out.push_back(r);
    }
  }
  return out;
}

}  // namespace dualpeg::verify
