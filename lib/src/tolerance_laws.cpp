// The laws of a tolerance study (tolerance_laws.hpp).
#include "dualpeg/tolerance_laws.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <numbers>

#include "dualpeg/errors.hpp"

namespace dualpeg {
namespace {

void require(bool ok, std::string_view what) {
  if (!ok) throw InputError(std::string(what));
}

}  // namespace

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

// ---------------------------------------------------------------- the laws

FixedLaw FixedLaw::read(const LawReader& r) { return {r.number("value")}; }
void FixedLaw::write(const LawWriter& w) const { w.number("value", value); }
void FixedLaw::validate() const { require(std::isfinite(value), "the value must be a finite number"); }

NormalLaw NormalLaw::truncated(double mean, double sd, double lo, double hi) {
  NormalLaw n{mean, sd, Truncation{lo, hi}};
  if (sd > 0) {
    n.truncation->mass_lo = normal_cdf((lo - mean) / sd);
    n.truncation->mass_hi = normal_cdf((hi - mean) / sd);
  }
  return n;
}
NormalLaw NormalLaw::read(const LawReader& r) {
  const double mean = r.number("mean");
  const double sd = r.number("sd");
  if (const auto t = r.pair("truncate")) return truncated(mean, sd, t->first, t->second);
  return {mean, sd, std::nullopt};
}
void NormalLaw::write(const LawWriter& w) const {
  w.number("mean", mean);
  w.number("sd", sd);
  if (truncation) w.pair("truncate", truncation->lo, truncation->hi);
}
void NormalLaw::validate() const {
  require(std::isfinite(mean) && std::isfinite(sd), "mean and sd must be finite numbers");
  require(sd >= 0, fmt::format("negative spread: sd = {} (must be >= 0)", sd));
  if (!truncation) return;
  const auto [lo, hi, mass_lo, mass_hi] = *truncation;
  require(std::isfinite(lo) && std::isfinite(hi), "truncation lo and hi must be finite");
  require(hi > lo, fmt::format("the truncation [{}, {}] is empty", lo, hi));
  if (sd == 0)
    require(lo <= mean && mean <= hi,
            fmt::format("the truncation [{}, {}] leaves no mass: sd = 0 at mean {}", lo, hi, mean));
  else
    require(mass_hi - mass_lo >= 1e-12,
            fmt::format("the truncation [{}, {}] leaves no mass ({:.3g} of the normal law)", lo, hi,
                        mass_hi - mass_lo));
}
double NormalLaw::quantile(double u) const {
  if (sd == 0) return mean;
  if (!truncation) return mean + sd * normal_quantile(u);
  // Inverse CDF of the truncated law: Φ⁻¹(Φ(a) + u·(Φ(b) − Φ(a))); in the
  // upper tail on the complements, where Φ has no digits left.
  const auto [lo, hi, mass_lo, mass_hi] = *truncation;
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
double NormalLaw::low() const {
  return truncation ? truncation->lo : mean + sd * normal_quantile(kUniformMin);
}
double NormalLaw::high() const {
  return truncation ? truncation->hi : mean + sd * normal_quantile(kUniformMax);
}
NormalLaw NormalLaw::scaled(double a) const {
  NormalLaw n{mean * a, sd * a, truncation};
  if (n.truncation) n.truncation->lo *= a, n.truncation->hi *= a;  // the masses stay
  return n;
}

UniformLaw UniformLaw::read(const LawReader& r) {
  const double lo = r.number("lo");
  return {lo, r.number("hi")};
}
void UniformLaw::write(const LawWriter& w) const {
  w.number("lo", lo);
  w.number("hi", hi);
}
void UniformLaw::validate() const {
  require(std::isfinite(lo) && std::isfinite(hi), "lo and hi must be finite numbers");
  require(hi >= lo, fmt::format("the interval is empty: hi = {} < lo = {}", hi, lo));
}

// ---------------------------------------------------------------- distributions

Distribution::Distribution(Law l)
    : law(std::move(l)), origin(std::visit([](const auto& x) { return x.given_as(); }, law)) {}

Distribution Distribution::fixed(double v) { return Distribution(FixedLaw{v}); }
Distribution Distribution::normal(double mean, double sd) { return Distribution(NormalLaw{mean, sd, std::nullopt}); }
Distribution Distribution::truncated_normal(double mean, double sd, double lo, double hi) {
  return Distribution(NormalLaw::truncated(mean, sd, lo, hi));
}
Distribution Distribution::uniform(double lo, double hi) { return Distribution(UniformLaw{lo, hi}); }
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
  std::visit([](const auto& x) { x.validate(); }, law);
}
double Distribution::quantile(double u) const {
  return std::visit([u](const auto& x) { return x.quantile(u); }, law);
}
Distribution Distribution::scaled(double a) const {
  Distribution d = *this;
  d.law = std::visit([a](const auto& x) -> Law { return x.scaled(a); }, law);
  return d;
}
double Distribution::low() const {
  return std::visit([](const auto& x) { return x.low(); }, law);
}
double Distribution::high() const {
  return std::visit([](const auto& x) { return x.high(); }, law);
}
std::string_view Distribution::name() const { return kLawNames[law.index()]; }
void Distribution::write(const LawWriter& w) const {
  std::visit([&w](const auto& x) { x.write(w); }, law);
}

namespace {
template <std::size_t... I>
std::optional<Distribution> read_named(std::string_view name, const LawReader& r,
                                       std::index_sequence<I...>) {
  std::optional<Distribution> out;
  ((name == kLawNames[I] ? (void)(out = Distribution(std::variant_alternative_t<I, Law>::read(r)))
                         : void()),
   ...);
  return out;
}
}  // namespace

std::optional<Distribution> read_law(std::string_view name, const LawReader& r) {
  return read_named(name, r, std::make_index_sequence<std::variant_size_v<Law>>{});
}

}  // namespace dualpeg
