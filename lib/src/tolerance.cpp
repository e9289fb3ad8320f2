#include "dualpeg/tolerance.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <fmt/format.h>
#include <limits>
#include <mutex>
#include <numbers>
#include <thread>
#include <type_traits>

#include "dualpeg/errors.hpp"
#include "dualpeg/parse.hpp"
#include "dualpeg/wedging.hpp"

namespace dualpeg {
namespace {

constexpr double kTwoPow52 = 4503599627370496.0;
// The extreme uniforms of the stream, (0 + 0.5)·2⁻⁵² and (2⁵² − 0.5)·2⁻⁵²,
// both exact doubles (with 53 bits the top one would round to 1).
constexpr double kUMin = 0.5 / kTwoPow52;
constexpr double kUMax = 1.0 - 0.5 / kTwoPow52;
// Tilts beyond this are not a peg-in-hole problem (states.cpp stops there too).
constexpr double kTiltLimit = 1.4;
// The insertion model's (insertion.hpp: validate).
constexpr double kInsertionTiltLimit = 0.2;

void require(bool ok, std::string_view what) {
  if (!ok) throw InputError(std::string(what));
}

// The [compliance] table (tolerance.hpp: validate), each message naming its key.
void validate_compliance(const Study& st) {
  const StudyCompliance& c = *st.compliance;
  const auto field = [](std::string_view key, const std::string& what) {
    return InputError(fmt::format("compliance.{}: {}", key, what));
  };
  const auto positive = [&](std::string_view key, double v) {
    if (!(std::isfinite(v) && v > 0))
      throw field(key, fmt::format("must be a finite number > 0 (got {})", v));
  };
  positive("kx", c.kx);
  positive("ktheta", c.ktheta);
  if (!(std::isfinite(c.lc) && c.lc >= 0))
    throw field("lc", fmt::format("must be a finite number >= 0 (got {})", c.lc));
  if (!(std::isfinite(c.chamfer_width) && c.chamfer_width >= 0))
    throw field("chamfer", fmt::format("the width must be a finite number >= 0 (got {})",
                                       c.chamfer_width));
  if (!(c.chamfer_angle > 0 && c.chamfer_angle < std::numbers::pi / 2))
    throw field("chamfer_angle", fmt::format("must be between 0 and 90 degrees (got {} deg)",
                                             c.chamfer_angle * 180 / std::numbers::pi));
  // chamfer.hpp: room for the two inner chamfers on the wall between the
  // holes, 2W < Sh − R1 − R2, for every part the laws can draw.
  const double wall = st.input(Input::Sh).low() - st.input(Input::R1Hole).high() -
                      st.input(Input::R2Hole).high();
  if (!(2 * c.chamfer_width < wall))
    throw field("chamfer", fmt::format("width {} leaves no wall between the holes: 2 x width must "
                                       "be < sh - R1 - R2 = {} (at the laws' ends)",
                                       c.chamfer_width, wall));
  if (c.steps < 1 || c.steps > 100000)
    throw field("steps", fmt::format("must be in [1, 100000] (got {})", c.steps));
  positive("force_max", c.force_max);
  if (c.force_bins < 1 || c.force_bins > 10000)
    throw field("force_bins", fmt::format("must be in [1, 10000] (got {})", c.force_bins));
  // insertion.hpp: validate refuses |θ0| ≥ 0.2 rad; a law that reaches it is
  // a study the model cannot run, not an outcome.
  const Distribution& theta = st.input(Input::Theta0);
  const double theta_max = std::max(std::abs(theta.low()), std::abs(theta.high()));
  if (!(theta_max < kInsertionTiltLimit))
    throw InputError(fmt::format("{}: the tilt can reach {} rad; the insertion model needs "
                                 "|theta0| < {} rad",
                                 input_key(Input::Theta0), theta_max, kInsertionTiltLimit));
}

}  // namespace

// ---------------------------------------------------------------- distributions

double normal_cdf(double z) { return 0.5 * std::erfc(-z / std::numbers::sqrt2); }

double normal_quantile(double p) {
  // P. J. Acklam, "An algorithm for computing the inverse normal cumulative
  // distribution function" (2003): rational approximations, relative error
  // 1.15e-9, then one Halley step on Φ (via erfc) to full double precision.
  static constexpr double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,
                                 -2.759285104469687e+02, 1.383577518672690e+02,
                                 -3.066479806614716e+01, 2.506628277459239e+00};
  static constexpr double b[] = {-5.447609879822406e+01, 1.615858368580409e+02,
                                 -1.556989798598866e+02, 6.680131188771972e+01,
                                 -1.328068155288572e+01};
  static constexpr double c[] = {-7.784894002430293e-03, -3.223964580411365e-01,
                                 -2.400758277161838e+00, -2.549732539343734e+00,
                                 4.374664141464968e+00,  2.938163982698783e+00};
  static constexpr double d[] = {7.784695709041462e-03, 3.224671290700398e-01,
                                 2.445134137142996e+00, 3.754408661907416e+00};
  if (!(p > 0 && p < 1)) {
    if (p == 0) return -std::numeric_limits<double>::infinity();
    if (p == 1) return std::numeric_limits<double>::infinity();
    return std::numeric_limits<double>::quiet_NaN();
  }
  constexpr double p_low = 0.02425;
  double x;
  if (p < p_low) {
    const double q = std::sqrt(-2 * std::log(p));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
  } else if (p <= 1 - p_low) {
    const double q = p - 0.5, r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1);
  } else {
    const double q = std::sqrt(-2 * std::log1p(-p));
    x = -(((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
  }
  // Halley: e = Φ(x) − p, u = e/φ(x), x ← x − u/(1 + x·u/2). Above the median
  // e is taken as (1 − p) − Q(x), Q = 1 − Φ, to keep the tail's digits.
  const double e = p > 0.5 ? (1 - p) - 0.5 * std::erfc(x / std::numbers::sqrt2)
                           : 0.5 * std::erfc(-x / std::numbers::sqrt2) - p;
  const double u = e * std::sqrt(2 * std::numbers::pi) * std::exp(x * x / 2);
  return x - u / (1 + x * u / 2);
}

Distribution Distribution::fixed(double v) {
  Distribution d;
  d.kind = Kind::Fixed;
  d.value = v;
  d.origin = "fixed";
  return d;
}
Distribution Distribution::normal(double mean, double sd) {
  Distribution d;
  d.kind = Kind::Normal;
  d.mean = mean;
  d.sd = sd;
  d.origin = "normal";
  return d;
}
Distribution Distribution::truncated_normal(double mean, double sd, double lo, double hi) {
  Distribution d = normal(mean, sd);
  d.truncated = true;
  d.lo = lo;
  d.hi = hi;
  d.origin = "truncated normal";
  if (sd > 0) {
    d.mass_lo = normal_cdf((lo - mean) / sd);
    d.mass_hi = normal_cdf((hi - mean) / sd);
  }
  return d;
}
Distribution Distribution::uniform(double lo, double hi) {
  Distribution d;
  d.kind = Kind::Uniform;
  d.lo = lo;
  d.hi = hi;
  d.origin = "uniform";
  return d;
}
Distribution Distribution::band_uniform(double nominal, double lower, double upper) {
  Distribution d = uniform(nominal + lower, nominal + upper);
  d.origin = fmt::format("band {:+g}/{:+g} read as uniform", lower, upper);
  return d;
}
Distribution Distribution::band_normal(double nominal, double lower, double upper, bool truncate) {
  const double centre = nominal + 0.5 * (lower + upper), sigma = (upper - lower) / 6;
  Distribution d = truncate ? truncated_normal(centre, sigma, nominal + lower, nominal + upper)
                            : normal(centre, sigma);
  d.origin = fmt::format("band {:+g}/{:+g} read as normal, half-width = 3 sd{}", lower, upper,
                         truncate ? ", truncated to the band" : "");
  return d;
}

void Distribution::validate() const {
  switch (kind) {
    case Kind::Fixed: require(std::isfinite(value), "the value must be a finite number"); return;
    case Kind::Uniform:
      require(std::isfinite(lo) && std::isfinite(hi), "lo and hi must be finite numbers");
      require(hi >= lo, fmt::format("the interval is empty: hi = {} < lo = {}", hi, lo));
      return;
    case Kind::Normal:
      require(std::isfinite(mean) && std::isfinite(sd), "mean and sd must be finite numbers");
      require(sd >= 0, fmt::format("negative spread: sd = {} (must be >= 0)", sd));
      if (truncated) {
        require(std::isfinite(lo) && std::isfinite(hi), "truncation lo and hi must be finite");
        require(hi > lo, fmt::format("the truncation [{}, {}] is empty", lo, hi));
        if (sd == 0)
          require(lo <= mean && mean <= hi,
                  fmt::format("the truncation [{}, {}] leaves no mass: sd = 0 at mean {}", lo, hi,
                              mean));
        else
          require(mass_hi - mass_lo >= 1e-12,
                  fmt::format("the truncation [{}, {}] leaves no mass ({:.3g} of the normal law)",
                              lo, hi, mass_hi - mass_lo));
      }
      return;
  }
}

double Distribution::quantile(double u) const {
  switch (kind) {
    case Kind::Fixed: return value;
    case Kind::Uniform: return lo + u * (hi - lo);
    case Kind::Normal: {
      if (sd == 0) return mean;
      if (!truncated) return mean + sd * normal_quantile(u);
      // Inverse CDF of the truncated law: Φ⁻¹(Φ(a) + u·(Φ(b) − Φ(a))); in the
      // upper tail on the complements, where Φ has no digits left.
      double z;
      const double a = (lo - mean) / sd;
      if (a > 0) {
        const double qa = 0.5 * std::erfc(a / std::numbers::sqrt2);  // Q(a) = 1 − Φ(a)
        const double qb = 0.5 * std::erfc((hi - mean) / sd / std::numbers::sqrt2);
        z = -normal_quantile(qa - u * (qa - qb));
      } else {
        z = normal_quantile(mass_lo + u * (mass_hi - mass_lo));
      }
      // Round-off at the ends may step a hair outside: keep the law's support.
      return std::clamp(mean + sd * z, lo, hi);
    }
  }
  return 0;
}

Distribution Distribution::scaled(double f) const {
  Distribution d = *this;
  d.value *= f;
  d.mean *= f;
  d.sd *= f;
  d.lo *= f;
  d.hi *= f;
  return d;
}

double Distribution::low() const {
  switch (kind) {
    case Kind::Fixed: return value;
    case Kind::Uniform: return lo;
    case Kind::Normal: return truncated ? lo : mean + sd * normal_quantile(kUMin);
  }
  return 0;
}
double Distribution::high() const {
  switch (kind) {
    case Kind::Fixed: return value;
    case Kind::Uniform: return hi;
    case Kind::Normal: return truncated ? hi : mean + sd * normal_quantile(kUMax);
  }
  return 0;
}

// ---------------------------------------------------------------- the study

std::string_view input_key(Input i) {
  static constexpr std::array<std::string_view, kInputs> keys = {
      "sp", "sh", "r1", "r2", "R1", "R2", "mu", "eps0", "theta0", "depth", "X", "Y"};
  return keys[static_cast<std::size_t>(index(i))];
}
std::string_view input_title(Input i) {
  static constexpr std::array<std::string_view, kInputs> titles = {
      "peg pitch Sp",         "hole pitch Sh",          "left peg radius r1",
      "right peg radius r2",  "left hole radius R1",    "right hole radius R2",
      "friction mu",          "lateral error eps0",     "angular error theta0 (rad)",
      "target depth",         "wrench X = Fx/Fz",       "wrench Y = M/(r Fz)"};
  return titles[static_cast<std::size_t>(index(i))];
}

void validate(const Study& st) {
  const auto field = [](Input i, const std::string& what) {
    return InputError(fmt::format("{}: {}", input_key(i), what));
  };
  check_samples(st.samples, "samples:");
  for (int k = 0; k < kInputs; ++k) {
    const auto i = static_cast<Input>(k);
    try {
      st.input(i).validate();
    } catch (const InputError& e) {
      throw field(i, e.what());
    }
  }
  const auto positive = [&](Input i, const char* what) {
    const double low = st.input(i).low();
    if (!(low > 0))
      throw field(i, fmt::format("{} must be > 0, but the law can draw {} (truncate it, lo > 0)",
                                 what, low));
  };
  positive(Input::Depth, "the target depth");
  positive(Input::Mu, "friction");
  for (Input i : {Input::R1Peg, Input::R2Peg, Input::R1Hole, Input::R2Hole, Input::Sp, Input::Sh})
    positive(i, "a length");
  const double theta_max = std::max(std::abs(st.input(Input::Theta0).low()),
                                    std::abs(st.input(Input::Theta0).high()));
  if (!(theta_max < kTiltLimit))
    throw field(Input::Theta0,
                fmt::format("the tilt can reach {} rad; it must stay below {} rad", theta_max,
                            kTiltLimit));
  if (!(std::isfinite(st.capture) && st.capture >= 0))
    throw InputError(fmt::format("capture: must be a finite number >= 0 (got {})", st.capture));
  if (st.depth_bins < 1 || st.depth_bins > 10000)
    throw InputError(fmt::format("depth_bins: must be in [1, 10000] (got {})", st.depth_bins));
  if (st.compliance) validate_compliance(st);
  const bool fixed_parts = std::none_of(
      st.inputs.begin(), st.inputs.begin() + index(Input::Mu),
      [](const Distribution& d) { return d.spread(); });
  if (fixed_parts) {
    Geometry g;
    g.sp = st.input(Input::Sp).value;
    g.sh = st.input(Input::Sh).value;
    g.r1 = st.input(Input::R1Peg).value;
    g.r2 = st.input(Input::R2Peg).value;
    g.mu = std::max(st.input(Input::Mu).low(), 1e-300);
    g.l = st.input(Input::Depth).low();
    try {
      validate(g, Holes{st.input(Input::R1Hole).value, st.input(Input::R2Hole).value});
    } catch (const InputError& e) {
      throw InputError(fmt::format("the fixed parts cannot be inserted at all: {}", e.what()));
    }
  }
}

// ---------------------------------------------------------------- random stream

std::array<std::uint32_t, 4> philox4x32_10(std::array<std::uint32_t, 4> ctr,
                                           std::array<std::uint32_t, 2> key) {
  // Salmon, Moraes, Dror, Shaw (SC'11), Random123's philox4x32 with R = 10.
  constexpr std::uint32_t M0 = 0xD2511F53u, M1 = 0xCD9E8D57u;
  constexpr std::uint32_t W0 = 0x9E3779B9u, W1 = 0xBB67AE85u;
  for (int round = 0; round < 10; ++round) {
    if (round > 0) key[0] += W0, key[1] += W1;
    const std::uint64_t p0 = std::uint64_t{M0} * ctr[0];
    const std::uint64_t p1 = std::uint64_t{M1} * ctr[2];
    const auto hi0 = static_cast<std::uint32_t>(p0 >> 32), lo0 = static_cast<std::uint32_t>(p0);
    const auto hi1 = static_cast<std::uint32_t>(p1 >> 32), lo1 = static_cast<std::uint32_t>(p1);
    ctr = {hi1 ^ ctr[1] ^ key[0], lo1, hi0 ^ ctr[3] ^ key[1], lo0};
  }
  return ctr;
}

namespace {
std::array<std::uint32_t, 4> block(std::uint64_t seed, std::uint64_t sample, int b) {
  return philox4x32_10({static_cast<std::uint32_t>(sample), static_cast<std::uint32_t>(sample >> 32),
                        static_cast<std::uint32_t>(b), 0u},
                       {static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32)});
}
double to_uniform(std::uint32_t hi, std::uint32_t lo) {
  const std::uint64_t k = ((std::uint64_t{hi} << 32) | lo) >> 12;  // 52 bits
  return (static_cast<double>(k) + 0.5) / kTwoPow52;
}
}  // namespace

double sample_uniform(std::uint64_t seed, std::uint64_t sample, Input i) {
  const int k = index(i);
  const auto w = block(seed, sample, k / 2);
  const auto j = static_cast<std::size_t>(2 * (k % 2));
  return to_uniform(w[j], w[j + 1]);
}

// ---------------------------------------------------------------- one sample

std::string_view outcome_name(Outcome o) {
  switch (o) {
    case Outcome::DoesNotEnter: return "does-not-enter";
    case Outcome::Inserted: return "inserted";
    case Outcome::TwoPoint: return "two-point";
    case Outcome::Jams: return "jams";
    case Outcome::Wedges: return "wedges";
  }
  return "";
}
std::string_view verdict_name(InsertionVerdict v) {
  switch (v) {
    case InsertionVerdict::DoesNotEnter: return "does-not-enter";
    case InsertionVerdict::Inserted: return "inserted";
    case InsertionVerdict::Jammed: return "jammed";
    case InsertionVerdict::Wedged: return "wedged";
    case InsertionVerdict::SolverFailed: return "solver-failed";
  }
  return "";
}
std::string_view no_entry_name(NoEntry r) {
  switch (r) {
    case NoEntry::None: return "none";
    case NoEntry::Parts: return "parts";
    case NoEntry::Offset: return "offset";
    case NoEntry::Tilt: return "tilt";
  }
  return "";
}

SampleInputs draw(const Study& st, std::uint64_t seed, std::uint64_t sample) {
  SampleInputs in;
  for (int b = 0; b < kInputs / 2; ++b) {
    const auto& d0 = st.inputs[static_cast<std::size_t>(2 * b)];
    const auto& d1 = st.inputs[static_cast<std::size_t>(2 * b + 1)];
    if (!d0.spread() && !d1.spread()) {
      in.value[static_cast<std::size_t>(2 * b)] = d0.value;
      in.value[static_cast<std::size_t>(2 * b + 1)] = d1.value;
      continue;
    }
    const auto w = block(seed, sample, b);
    for (int j = 0; j < 2; ++j) {
      const auto k = static_cast<std::size_t>(2 * b + j);
      const auto& d = st.inputs[k];
      if (!d.spread()) {
        in.value[k] = d.value;
        continue;
      }
      const double u = to_uniform(w[static_cast<std::size_t>(2 * j)],
                                  w[static_cast<std::size_t>(2 * j + 1)]);
      in.value[k] = d.quantile(u);
      in.bin[k] = static_cast<std::uint8_t>(std::min(kBins - 1, static_cast<int>(u * kBins)));
    }
  }
  return in;
}

bool sites_can_wedge(const Geometry& g, const Holes& h, const Pose& pose, SiteSet active) {
  // The exact contacts at the pose (names left empty: no allocation on the hot path).
  std::array<FrictionContact, 8> cs;
  std::size_t n = 0;
  for (Site s : kAllSites)
    if (active.contains(s)) {
      const SiteState at = site_state(g, h, pose, s);
      cs[n].p = at.p_OC;
      cs[n].n = at.n;
      cs[n].mu = g.mu;
      ++n;
    }
  if (n < 2) return false;  // one contact cannot balance itself
  if (n == 2) return two_contact_wedging(cs[0], cs[1]);
  return wedging_possible(std::span<const FrictionContact>(cs.data(), n));
}

namespace {

// Whether the wrench (X, Y) jams the two-point state: outside the slide region
// of its sliding line (jam side) or beyond the one-point limits |X| = 1/μ
// (docs/design.md, Whitney's reading). The paper's small-angle model at depth l.
bool wrench_jams(const Geometry& g, SiteSet active, Tilt tilt, double X, double Y) {
  if (std::abs(X) > 1 / g.mu) return true;
  State st;
  st.active = active;
  st.tilt = tilt;
  for (Mode m : kAllModes)
    if (mode_sites(m, tilt) == active) st.mode = m;
  const auto line = state_line(st, g);
  if (!line) return false;  // no line (one site or an unknown split): nothing says it jams
  const double side = line->vertical ? X - line->x : Y - line->at(X);
  return line->jam_side * side > 0;
}

}  // namespace

SampleResult evaluate(const Study& st, const SampleInputs& in) {
  SampleResult out;
  Geometry g;
  g.sp = in[Input::Sp];
  g.sh = in[Input::Sh];
  g.r1 = in[Input::R1Peg];
  g.r2 = in[Input::R2Peg];
  g.mu = in[Input::Mu];
  g.l = in[Input::Depth];
  const Holes h{in[Input::R1Hole], in[Input::R2Hole]};
  const double theta = in[Input::Theta0], eps0 = in[Input::Eps0];

  // Parts that cannot be made or do not fit untilted (the rules of
  // parts.hpp: validate, checked here without exceptions).
  const double c1 = h.R1 - g.r1, c2 = h.R2 - g.r2;
  if (!(g.r1 > 0 && g.r2 > 0 && g.sp >= g.r1 + g.r2 && c1 > 0 && c2 > 0 && g.sh > h.R1 + h.R2 &&
        std::abs(g.sh - g.sp) <= c1 + c2)) {
    out.no_entry = NoEntry::Parts;
    return out;
  }
  // Entry window at the depth where both tip corners are just inside.
  const double scale = g.sh + h.R1 + h.R2;
  const double l_entry =
      std::sin(std::abs(theta)) * (g.sp / 2 + (theta >= 0 ? g.r2 : g.r1)) + 1e-9 * scale;
  const auto bounds = offset_bounds(g, h, l_entry, theta);
  double lo = -std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto& b : bounds) {
    if (b.lower) lo = std::max(lo, b.x0_bound);
    else hi = std::min(hi, b.x0_bound);
  }
  if (!(lo <= hi)) {
    out.no_entry = NoEntry::Tilt;
    return out;
  }
  if (eps0 < lo - st.capture || eps0 > hi + st.capture) {
    out.no_entry = NoEntry::Offset;
    return out;
  }
  out.wedging_free_depth = g.l;
  out.outcome = Outcome::Inserted;
  if (theta == 0) return out;  // an untilted pair fits at every depth
  const FormingDepth fd = forming_depth(g, h, theta);
  if (!fd.exists) {
    // Entry fitted but the pair gets stuck before both pegs are in (only a hair
    // past l_entry): it does not enter.
    out.outcome = Outcome::DoesNotEnter;
    out.no_entry = NoEntry::Tilt;
    out.wedging_free_depth = 0;
    return out;
  }
  if (!(fd.l < g.l)) return out;  // the target depth comes first
  out.two_point = true;
  out.depth = fd.l;
  out.active = fd.active;
  out.can_wedge = sites_can_wedge(g, h, Pose{fd.x0, fd.l, theta}, fd.active);
  if (out.can_wedge) {
    out.outcome = Outcome::Wedges;
    out.wedging_free_depth = fd.l;
  } else if (st.has_wrench) {
    Geometry at = g;
    at.l = fd.l;
    out.outcome = wrench_jams(at, fd.active, theta > 0 ? Tilt::Plus : Tilt::Minus,
                              in[Input::WrenchX], in[Input::WrenchY])
                      ? Outcome::Jams
                      : Outcome::TwoPoint;
  } else {
    out.outcome = Outcome::TwoPoint;
  }
  return out;
}

// ---------------------------------------------------------------- counts

Tally::Tally(int depth_bins, int force_bins)
    : depth_wedges(static_cast<std::size_t>(depth_bins)),
      depth_no_wedge(static_cast<std::size_t>(depth_bins)),
      depth_target(static_cast<std::size_t>(depth_bins)),
      peak_force(static_cast<std::size_t>(force_bins)) {}

Tally Tally::of(const Study& st) {
  return Tally(st.depth_bins, st.compliance ? st.compliance->force_bins : 0);
}

namespace {
// The bin of v in `bins` equal bins over [0, range], the last one closed.
std::size_t histogram_bin(double v, double range, std::size_t bins) {
  if (!(v > 0) || !(range > 0)) return 0;
  const double b = std::floor(v / range * static_cast<double>(bins));
  return std::min(bins - 1, static_cast<std::size_t>(b));
}

// The running exact extremes of a quantity over the `seen` samples so far.
void extend(double& lo, double& hi, std::uint64_t seen, double v_lo, double v_hi) {
  lo = seen ? std::min(lo, v_lo) : v_lo;
  hi = seen ? std::max(hi, v_hi) : v_hi;
}

template <class A>
void add_counts(A& into, const A& from) {
  for (std::size_t k = 0; k < into.size(); ++k) into[k] += from[k];
}
}  // namespace

void Tally::add(const SampleResult& r, const SampleInputs& in, const Study& st) {
  ++samples;
  const auto o = static_cast<std::size_t>(index(r.outcome));
  ++outcomes[o];
  if (r.no_entry != NoEntry::None) ++no_entry[static_cast<std::size_t>(r.no_entry) - 1];
  const double range = st.depth_range();
  const std::size_t bins = depth_wedges.size();
  if (r.two_point) {
    extend(two_point_min, two_point_max, two_points, r.depth, r.depth);
    ++two_points;
    (r.can_wedge ? depth_wedges : depth_no_wedge)[histogram_bin(r.depth, range, bins)]++;
  }
  if (r.outcome != Outcome::DoesNotEnter && !r.can_wedge)
    ++depth_target[histogram_bin(r.wedging_free_depth, range, bins)];
  for (std::size_t i = 0; i < static_cast<std::size_t>(kInputs); ++i)
    if (st.inputs[i].spread()) ++by_bin[i][in.bin[i]][o];
  if (!r.insertion) return;
  const SampleInsertion& ins = *r.insertion;
  const auto v = static_cast<std::size_t>(index(ins.verdict));
  ++verdicts[v];
  if (ins.has_force()) {
    extend(peak_force_min, peak_force_max, forces, ins.peak_force, ins.peak_force);
    ++forces;
    const double top = st.compliance->force_max;
    if (ins.peak_force > top) ++peak_force_over;
    else ++peak_force[histogram_bin(ins.peak_force, top, peak_force.size())];
  }
  for (std::size_t i = 0; i < static_cast<std::size_t>(kInputs); ++i)
    if (st.inputs[i].spread()) ++verdict_by_bin[i][in.bin[i]][v];
}

void Tally::merge(const Tally& other) {
  if (other.depth_wedges.size() != depth_wedges.size())
    throw InputError(fmt::format("cannot merge tallies with {} and {} depth bins",
                                 depth_wedges.size(), other.depth_wedges.size()));
  if (other.peak_force.size() != peak_force.size())
    throw InputError(fmt::format("cannot merge tallies with {} and {} peak-force bins",
                                 peak_force.size(), other.peak_force.size()));
  if (other.two_points)
    extend(two_point_min, two_point_max, two_points, other.two_point_min, other.two_point_max);
  if (other.forces)
    extend(peak_force_min, peak_force_max, forces, other.peak_force_min, other.peak_force_max);
  two_points += other.two_points;
  forces += other.forces;
  samples += other.samples;
  peak_force_over += other.peak_force_over;
  add_counts(outcomes, other.outcomes);
  add_counts(no_entry, other.no_entry);
  add_counts(verdicts, other.verdicts);
  add_counts(depth_wedges, other.depth_wedges);
  add_counts(depth_no_wedge, other.depth_no_wedge);
  add_counts(depth_target, other.depth_target);
  add_counts(peak_force, other.peak_force);
  for (std::size_t i = 0; i < by_bin.size(); ++i)
    for (std::size_t b = 0; b < by_bin[i].size(); ++b) {
      add_counts(by_bin[i][b], other.by_bin[i][b]);
      add_counts(verdict_by_bin[i][b], other.verdict_by_bin[i][b]);
    }
}

void Tally::check(const Study& st) const {
  const auto require = [](bool ok, std::string_view key, const std::string& what) {
    if (!ok) throw InputError(fmt::format("tally.{}: {}", key, what));
  };
  // Sums of counts each at most samples (<= 2^53 each, a few dozen terms: no
  // overflow once each count is checked).
  const auto sum = [&](const auto& counts, std::string_view key) {
    std::uint64_t total = 0;
    for (std::uint64_t c : counts) {
      require(c <= samples, key, fmt::format("a count of {} in a tally of {} samples", c, samples));
      total += c;
    }
    return total;
  };
  const auto equal = [&](std::uint64_t got, std::uint64_t want, std::string_view key, std::string_view of) {
    require(got == want, key, fmt::format("the counts add up to {}, but {} is {}", got, of, want));
  };
  const auto at = [](const auto& counts, auto which) { return counts[static_cast<std::size_t>(index(which))]; };
  require(depth_wedges.size() == static_cast<std::size_t>(st.depth_bins) &&
              depth_no_wedge.size() == depth_wedges.size() && depth_target.size() == depth_wedges.size(),
          "depth_wedges", fmt::format("the study has {} depth bins", st.depth_bins));
  equal(sum(outcomes, "outcomes"), samples, "outcomes", "tally.samples");
  require(st.has_wrench || at(outcomes, Outcome::Jams) == 0, "outcomes",
          "jams counted in a study without a [wrench]");
  const std::uint64_t dne = at(outcomes, Outcome::DoesNotEnter), wedges = at(outcomes, Outcome::Wedges);
  const std::uint64_t slides = at(outcomes, Outcome::TwoPoint) + at(outcomes, Outcome::Jams);
  equal(sum(no_entry, "no_entry"), dne, "no_entry", "does-not-enter");
  require(two_points == slides + wedges, "two_points",
          fmt::format("{} two-point contacts, but two-point + jams + wedges is {}", two_points, slides + wedges));
  equal(sum(depth_wedges, "depth_wedges"), wedges, "depth_wedges", "wedges");
  equal(sum(depth_no_wedge, "depth_no_wedge"), slides, "depth_no_wedge", "two-point + jams");
  equal(sum(depth_target, "depth_target"), samples - dne - wedges, "depth_target",
        "the entering samples that do not wedge");
  // Extremes over `seen` values: 0 when none, else ordered, in [lo_end, hi_end]
  // and in the first and last non-empty bins of the histogram `h` over
  // [0, range] (the values at or below range).
  const auto extremes = [&](double lo, double hi, std::uint64_t seen, std::string_view key,
                            double lo_end, double hi_end, std::vector<std::uint64_t> h, double range) {
    if (!seen) {
      require(lo == 0 && hi == 0, key, "min and max must be 0 when no sample has one");
      return;
    }
    require(std::isfinite(lo) && std::isfinite(hi) && lo_end <= lo && lo <= hi && hi <= hi_end, key,
            fmt::format("min {} and max {} must satisfy {} <= min <= max <= {}", lo, hi, lo_end, hi_end));
    const auto first = std::find_if(h.begin(), h.end(), [](auto c) { return c > 0; });
    const auto last = std::find_if(h.rbegin(), h.rend(), [](auto c) { return c > 0; });
    if (lo <= range)
      require(first != h.end() && static_cast<std::size_t>(first - h.begin()) == histogram_bin(lo, range, h.size()),
              key, fmt::format("min {} is not in the histogram's first non-empty bin", lo));
    if (hi <= range)
      require(last != h.rend() && static_cast<std::size_t>(h.rend() - last) - 1 == histogram_bin(hi, range, h.size()),
              key, fmt::format("max {} is not in the histogram's last non-empty bin", hi));
  };
  std::vector<std::uint64_t> two_point_depths(depth_wedges.size());
  for (std::size_t b = 0; b < depth_wedges.size(); ++b) two_point_depths[b] = depth_wedges[b] + depth_no_wedge[b];
  extremes(two_point_min, two_point_max, two_points, "two_point_min/max", 0, st.depth_range(), two_point_depths,
           st.depth_range());
  // Each input's decile counts: its outcomes (or verdicts) again, when it has spread.
  const auto deciles = [&](const auto& by_input, const auto& totals, std::string_view key,
                           const auto& name_of) {
    for (std::size_t i = 0; i < by_input.size(); ++i) {
      const std::string name = fmt::format("{}[{}] ({})", key, i, input_key(static_cast<Input>(i)));
      for (std::size_t o = 0; o < totals.size(); ++o) {
        std::uint64_t total = 0;
        for (const auto& bin : by_input[i]) {
          require(bin[o] <= samples, name, fmt::format("a count of {} in a tally of {} samples", bin[o], samples));
          total += bin[o];
        }
        if (!st.inputs[i].spread())
          require(total == 0, name, "the input is fixed: it has no decile counts");
        else
          require(total == totals[o], name,
                  fmt::format("its deciles count {} {}, the tally {}", total, name_of(o), totals[o]));
      }
    }
  };
  deciles(by_bin, outcomes, "by_bin", [](std::size_t o) { return outcome_name(kAllOutcomes[o]); });
  if (!st.compliance) {
    require(sum(verdicts, "verdicts") == 0 && peak_force.empty() && forces == 0 && peak_force_over == 0,
            "verdicts", "insertion counts in a study without a [compliance]");
    return;
  }
  const StudyCompliance& c = *st.compliance;
  require(peak_force.size() == static_cast<std::size_t>(c.force_bins), "peak_force",
          fmt::format("the study has {} peak-force bins", c.force_bins));
  equal(sum(verdicts, "verdicts"), samples, "verdicts", "tally.samples");
  const std::uint64_t with_force = at(verdicts, InsertionVerdict::Inserted) +
                                   at(verdicts, InsertionVerdict::Jammed) + at(verdicts, InsertionVerdict::Wedged);
  require(forces == with_force, "forces",
          fmt::format("{} peak forces, but inserted + jammed + wedged is {}", forces, with_force));
  require(peak_force_over <= forces, "peak_force_over", fmt::format("{} above the range of {} peaks", peak_force_over, forces));
  equal(sum(peak_force, "peak_force"), forces - peak_force_over, "peak_force", "forces - peak_force_over");
  require((peak_force_over > 0) == (forces > 0 && peak_force_max > c.force_max), "peak_force_over",
          fmt::format("{} peaks above force_max {} but the largest is {}", peak_force_over, c.force_max,
                      peak_force_max));
  const double inf = std::numeric_limits<double>::infinity();
  extremes(peak_force_min, peak_force_max, forces, "peak_force_min/max", -inf, inf, peak_force, c.force_max);
  deciles(verdict_by_bin, verdicts, "verdict_by_bin",
          [](std::size_t v) { return verdict_name(kAllInsertionVerdicts[v]); });
}

IndexRange shard_range(std::uint64_t samples, std::uint64_t i, std::uint64_t n) {
  if (n == 0 || i >= n)
    throw InputError(fmt::format("shard {}/{}: need 0 <= I < N", i, n));
  if (n > (std::uint64_t{1} << 32)) throw InputError(fmt::format("shard {}/{}: N must be <= 2^32", i, n));
  // ⌊k·samples/n⌋ = k·q + ⌊k·r/n⌋ with samples = q·n + r, exact without overflow.
  const std::uint64_t q = samples / n, r = samples % n;
  const auto at = [&](std::uint64_t k) { return k * q + (k * r) / n; };
  return {at(i), at(i + 1)};
}

Tally run(const Study& st, std::uint64_t seed, std::uint64_t first, std::uint64_t end,
          int threads, const Progress& progress, const EachSample& each,
          const InsertionModel& insertion) {
  validate(st);
  if (st.compliance && !insertion)
    throw InputError("compliance: the study has a [compliance] but the run was given no insertion "
                     "model (tolerance_insertion.hpp: insertion_model())");
  if (end < first) throw InputError("samples: the range is reversed");
  check_samples(end - first, "samples: the range's size", 0);
  if (threads < 1) throw InputError(fmt::format("threads: must be >= 1 (got {})", threads));
  const std::uint64_t total = end - first;
  // Work is handed out in chunks of samples: large for the geometry-only
  // evaluation (< 1 µs a sample), one sample at a time when each runs an
  // insertion (tens of ms), so that every thread has work.
  const std::uint64_t kChunk = st.compliance ? 1 : 4096;
  const std::uint64_t chunks = (total + kChunk - 1) / kChunk;
  struct Kept {
    SampleInputs in;
    SampleResult r;
  };
  std::vector<Kept> kept(each ? total : 0);
  std::atomic<std::uint64_t> next{0}, done{0};
  std::atomic<int> running{threads};
  std::vector<Tally> tallies(static_cast<std::size_t>(threads), Tally::of(st));
  std::exception_ptr failure;
  std::mutex failure_mutex;
  const auto work = [&](std::size_t t) {
    try {
      for (std::uint64_t c; (c = next.fetch_add(1)) < chunks;) {
        const std::uint64_t b = first + c * kChunk, e = std::min(end, b + kChunk);
        for (std::uint64_t i = b; i < e; ++i) {
          const SampleInputs in = draw(st, seed, i);
          SampleResult r = evaluate(st, in);
          if (st.compliance) r.insertion = insertion(st, in);
          tallies[t].add(r, in, st);
          if (each) kept[i - first] = {in, r};
        }
        done.fetch_add(e - b);
      }
    } catch (...) {
      std::lock_guard lock(failure_mutex);
      if (!failure) failure = std::current_exception();
      next.store(chunks);
    }
    running.fetch_sub(1);
  };
  if (threads == 1 && !progress) {
    work(0);
  } else {
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t) pool.emplace_back(work, static_cast<std::size_t>(t));
    if (progress)
      while (running.load() > 0) {
        progress(done.load(), total);
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
      }
    for (auto& th : pool) th.join();
    if (progress && !failure) progress(total, total);
  }
  if (failure) std::rethrow_exception(failure);
  Tally out = Tally::of(st);
  for (const auto& t : tallies) out.merge(t);
  if (each)
    for (std::uint64_t i = 0; i < total; ++i) each(first + i, kept[i].in, kept[i].r);
  return out;
}

// ---------------------------------------------------------------- statistics

std::uint64_t outcome_failures(const std::array<std::uint64_t, kOutcomes>& c) {
  return c[static_cast<std::size_t>(index(Outcome::DoesNotEnter))] +
         c[static_cast<std::size_t>(index(Outcome::Jams))] +
         c[static_cast<std::size_t>(index(Outcome::Wedges))];
}
std::uint64_t insertion_failures(const std::array<std::uint64_t, kInsertionVerdicts>& c) {
  return c[static_cast<std::size_t>(index(InsertionVerdict::DoesNotEnter))] +
         c[static_cast<std::size_t>(index(InsertionVerdict::Jammed))] +
         c[static_cast<std::size_t>(index(InsertionVerdict::Wedged))];
}

Interval wilson(std::uint64_t k, std::uint64_t n, double z) {
  if (n == 0) return {0, 1};
  // The ends for m successes are (a ∓ z·s)/(n + z²) with a = m + z²/2 and
  // s = √(m(n − m)/n + z²/4). The + end has no cancellation; the − end does
  // (centre − half-width left 2⁻⁵⁸ for 0 of 100), so it is written as
  // m² / (n·(a + z·s)): (a − z·s)(a + z·s) = m²(1 + z²/n). So 0 successes give
  // the lower end 0 exactly, and the mirror (n − k failures) gives k = n the
  // upper end 1 exactly, each end keeping its relative precision.
  const double nn = static_cast<double>(n), z2 = z * z;
  const auto ends = [&](double m) {
    const double plus = m + z2 / 2 + z * std::sqrt(m * (nn - m) / nn + z2 / 4);
    return Interval{m * m / (nn * plus), plus / (nn + z2)};
  };
  if (2 * k <= n) return ends(static_cast<double>(k));
  const Interval mirror = ends(static_cast<double>(n - k));
  return {1 - mirror.hi, 1 - mirror.lo};
}

namespace {

template <class What>
auto rate(What o, std::uint64_t k, std::uint64_t n) {
  using Rate = std::conditional_t<std::is_same_v<What, Outcome>, OutcomeRate, VerdictRate>;
  return Rate{o, k, n ? static_cast<double>(k) / static_cast<double>(n) : 0.0, wilson(k, n)};
}

// Adjusted binned main-effect index of an indicator (tolerance.hpp).
double main_effect(const std::array<std::uint64_t, kBins>& n_b,
                   const std::array<std::uint64_t, kBins>& k_b) {
  std::uint64_t n = 0, k = 0;
  for (int b = 0; b < kBins; ++b) n += n_b[static_cast<std::size_t>(b)], k += k_b[static_cast<std::size_t>(b)];
  if (n < 2 || k == 0 || k == n) return 0;
  const double nn = static_cast<double>(n), p = static_cast<double>(k) / nn;
  double between = 0;
  for (std::size_t b = 0; b < static_cast<std::size_t>(kBins); ++b) {
    if (n_b[b] == 0) continue;
    const double pb = static_cast<double>(k_b[b]) / static_cast<double>(n_b[b]);
    between += static_cast<double>(n_b[b]) * (pb - p) * (pb - p);
  }
  const double eta2 = between / (nn * p * (1 - p));
  const double null = (kBins - 1) / (nn - 1);
  return null < 1 ? (eta2 - null) / (1 - null) : 0.0;
}

}  // namespace

Summary summarise(const Study& st, const Tally& t) {
  Summary s;
  s.samples = t.samples;
  for (Outcome o : kAllOutcomes)
    s.outcomes[static_cast<std::size_t>(index(o))] =
        rate(o, t.outcomes[static_cast<std::size_t>(index(o))], t.samples);
  s.no_entry = t.no_entry;
  s.failure = rate(Outcome::Wedges, outcome_failures(t.outcomes), t.samples);
  for (InsertionVerdict v : kAllInsertionVerdicts)
    s.verdicts[static_cast<std::size_t>(index(v))] =
        rate(v, t.verdicts[static_cast<std::size_t>(index(v))], t.samples);
  s.insertion_failure = rate(InsertionVerdict::Wedged, insertion_failures(t.verdicts), t.samples);

  // Wedging-free depth: the wedging samples' two-point depth and the others'
  // target depth, one histogram.
  const std::size_t bins = t.depth_wedges.size();
  const double range = st.depth_range();
  s.resolution = bins ? range / static_cast<double>(bins) : 0;
  // With a fixed target depth the non-wedging samples are a point mass there,
  // which is kept exact rather than spread over its bin.
  const Distribution& target = st.input(Input::Depth);
  std::vector<std::uint64_t> h(bins);
  std::uint64_t entering = 0, at_target = 0;
  for (std::size_t b = 0; b < bins; ++b) {
    h[b] = t.depth_wedges[b] + (target.spread() ? t.depth_target[b] : 0);
    at_target += target.spread() ? 0 : t.depth_target[b];
    entering += t.depth_wedges[b] + t.depth_target[b];
  }
  if (entering > 0)
    for (double p : {0.001, 0.01, 0.05, 0.1, 0.5}) {
      const double want = p * static_cast<double>(entering);
      double before = 0, depth = target.spread() ? range : target.value;
      for (std::size_t b = 0; b < bins; ++b) {
        const double here = static_cast<double>(h[b]);
        if (before + here >= want && here > 0) {
          depth = (static_cast<double>(b) + (want - before) / here) * s.resolution;
          break;
        }
        before += here;
      }
      // Not reached in the histogram: the fixed target depth's point mass (all
      // wedging depths are below it).
      s.wedging_free_quantiles.emplace_back(p, depth);
    }

  for (int k = 0; k < kInputs; ++k) {
    const auto i = static_cast<Input>(k);
    const Distribution& d = st.input(i);
    if (!d.spread()) continue;
    InputSensitivity sens;
    sens.input = i;
    std::array<std::uint64_t, kBins> n_b{}, fail_b{}, insertion_fail_b{};
    for (std::size_t b = 0; b < static_cast<std::size_t>(kBins); ++b) {
      auto& bin = sens.bins[b];
      bin.lo = b == 0 ? d.low() : d.quantile(static_cast<double>(b) / kBins);
      bin.hi = b + 1 == kBins ? d.high() : d.quantile(static_cast<double>(b + 1) / kBins);
      bin.outcomes = t.by_bin[static_cast<std::size_t>(k)][b];
      bin.verdicts = t.verdict_by_bin[static_cast<std::size_t>(k)][b];
      for (auto c : bin.outcomes) bin.samples += c;
      n_b[b] = bin.samples;
      fail_b[b] = outcome_failures(bin.outcomes);
      insertion_fail_b[b] = insertion_failures(bin.verdicts);
    }
    sens.failure = main_effect(n_b, fail_b);
    sens.insertion_failure = main_effect(n_b, insertion_fail_b);
    // The index of each outcome (or verdict) indicator from its decile counts.
    const auto index_of = [&](auto count_in) {
      std::array<std::uint64_t, kBins> k_b{};
      for (std::size_t b = 0; b < static_cast<std::size_t>(kBins); ++b) k_b[b] = count_in(sens.bins[b]);
      return main_effect(n_b, k_b);
    };
    for (Outcome o : kAllOutcomes)
      sens.by_outcome[static_cast<std::size_t>(index(o))] = index_of(
          [o](const InputSensitivity::Bin& b) { return b.outcomes[static_cast<std::size_t>(index(o))]; });
    for (InsertionVerdict v : kAllInsertionVerdicts)
      sens.by_verdict[static_cast<std::size_t>(index(v))] = index_of(
          [v](const InputSensitivity::Bin& b) { return b.verdicts[static_cast<std::size_t>(index(v))]; });
    s.sensitivity.push_back(sens);
  }
  const bool by_insertion = st.compliance.has_value();
  std::stable_sort(s.sensitivity.begin(), s.sensitivity.end(), [by_insertion](const auto& a, const auto& b) {
    return by_insertion ? a.insertion_failure > b.insertion_failure : a.failure > b.failure;
  });
  return s;
}

}  // namespace dualpeg
