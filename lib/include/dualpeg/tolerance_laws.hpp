// dualpeg — the laws a tolerance study draws its inputs from (tolerance.hpp).
//
// One struct per law holds its parameters and everything that depends on which
// law it is: its name in a study file, how a reader gives it and a report
// writes it, its checks, its quantile and the ends of its draws. `Law` below is
// the one table of laws: names, reading and iteration come from it. A new law
// is one struct and one entry in `Law`, nothing else.
//
// Every draw is quantile(u) of a uniform u of the random stream, so the
// input's decile bin of a draw is floor(10·u) whatever the law.
#pragma once

#include <array>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>

namespace dualpeg {

// The standard normal CDF Φ and its inverse (Acklam's rational approximation
// refined by one Halley step on erfc: relative error ~1e-15).
double normal_cdf(double z);
double normal_quantile(double p);

// The smallest and largest uniform of the random stream (tolerance.hpp:
// sample_uniform), (0 + 0.5)·2⁻⁵² and (2⁵² − 0.5)·2⁻⁵², both exact doubles.
inline constexpr double kUniformMin = 0.5 / 4503599627370496.0;
inline constexpr double kUniformMax = 1.0 - 0.5 / 4503599627370496.0;

// How a reader gives a law's parameters by their study-file keys: `number`
// returns the required number `key` (and throws, naming it, when it is missing
// or not a number); `pair` returns the optional pair `key` = [lo, hi] (empty
// when it is not given).
struct LawReader {
  std::function<double(std::string_view key)> number;
  std::function<std::optional<std::pair<double, double>>(std::string_view key)> pair;
};
// What a report receives of a law's parameters, under the same keys.
struct LawWriter {
  std::function<void(std::string_view key, double v)> number;
  std::function<void(std::string_view key, double lo, double hi)> pair;
};

// Each law: `name` (the study file's dist), read/write (its keys), given_as
// (the default description for reports), validate (throws InputError without
// the field's name; the reader adds it), quantile at u ∈ (0, 1), low/high (the
// ends of a draw: u in [kUniformMin, kUniformMax]) and scaled (the law of a·X,
// a > 0: a diameter's law → the radius's).

// A fixed value: no draw.
struct FixedLaw {
  static constexpr std::string_view name = "fixed";
  double value = 0;

  static FixedLaw read(const LawReader& r);
  void write(const LawWriter& w) const;
  std::string given_as() const { return "fixed"; }
  void validate() const;
  double quantile(double) const { return value; }
  double low() const { return value; }
  double high() const { return value; }
  FixedLaw scaled(double a) const { return {value * a}; }
};

// A normal law N(mean, sd²), or with a truncation the law of X given lo ≤ X ≤ hi.
struct NormalLaw {
  static constexpr std::string_view name = "normal";
  struct Truncation {
    double lo = 0, hi = 0;
    double mass_lo = 0, mass_hi = 1;  // Φ at the ends (when sd > 0)
  };
  double mean = 0, sd = 0;
  std::optional<Truncation> truncation;

  // The truncated law, its masses computed once (quantile's hot path).
  static NormalLaw truncated(double mean, double sd, double lo, double hi);
  static NormalLaw read(const LawReader& r);  // mean, sd, optional truncate = [lo, hi]
  void write(const LawWriter& w) const;
  std::string given_as() const { return truncation ? "truncated normal" : "normal"; }
  void validate() const;
  double quantile(double u) const;
  // An untruncated law draws within mean ± 8.21σ exactly (the stream's extreme
  // uniforms): these are those ends, not a rule of thumb.
  double low() const;
  double high() const;
  NormalLaw scaled(double a) const;
};

// The uniform law on [lo, hi].
struct UniformLaw {
  static constexpr std::string_view name = "uniform";
  double lo = 0, hi = 0;

  static UniformLaw read(const LawReader& r);  // lo, hi
  void write(const LawWriter& w) const;
  std::string given_as() const { return "uniform"; }
  void validate() const;
  double quantile(double u) const { return lo + u * (hi - lo); }
  double low() const { return lo; }
  double high() const { return hi; }
  UniformLaw scaled(double a) const { return {lo * a, hi * a}; }
};

// The table of laws (see the file comment).
using Law = std::variant<FixedLaw, NormalLaw, UniformLaw>;

namespace detail {
template <class V>
struct LawNames;
template <class... L>
struct LawNames<std::variant<L...>> {
  static constexpr std::array<std::string_view, sizeof...(L)> value = {L::name...};
};
}  // namespace detail
// The laws' names in table order: "fixed", "normal", "uniform".
inline constexpr auto kLawNames = detail::LawNames<Law>::value;

// One input's law and how the study gave it.
struct Distribution {
  Law law;
  std::string origin;  // how the study gave it ("band -0.01/+0.01 read as normal, ..."), for reports

  Distribution() = default;
  explicit Distribution(Law l);  // origin: the law's given_as()

  static Distribution fixed(double v);
  static Distribution normal(double mean, double sd);
  static Distribution truncated_normal(double mean, double sd, double lo, double hi);
  static Distribution uniform(double lo, double hi);
  // A tolerance band nominal + [lower, upper] read as uniform on the band, or
  // as normal centred on the band with half-width = 3σ (truncated to the band
  // when truncate is set).
  static Distribution band_uniform(double nominal, double lower, double upper);
  static Distribution band_normal(double nominal, double lower, double upper, bool truncate);

  // Throws InputError (message without the field name; the reader adds it):
  // non-finite parameters, sd < 0, hi < lo, a truncation whose probability
  // mass is below 1e-12.
  void validate() const;
  bool spread() const { return !std::holds_alternative<FixedLaw>(law); }
  // The inverse CDF at u ∈ (0, 1) (truncated normal: of the truncated law).
  double quantile(double u) const;
  // The same law scaled by a > 0 (a diameter's law → the radius's).
  Distribution scaled(double a) const;
  // The smallest and largest value a draw can take (a fixed law: its value).
  double low() const;
  double high() const;
  // The study file's dist: one of kLawNames.
  std::string_view name() const;
  void write(const LawWriter& w) const;
};

// The law named `name` (one of kLawNames) read from r, with its default
// origin; empty for a name that is no law's. Not validated.
std::optional<Distribution> read_law(std::string_view name, const LawReader& r);

}  // namespace dualpeg
