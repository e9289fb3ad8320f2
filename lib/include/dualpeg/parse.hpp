// dualpeg — reading a number from text: the one grammar every reader uses
// (command-line flags, ranges, lists, wrench CSV fields).
//
// The grammar (docs/robustness.md "Numbers"), nothing else:
//   number  = [ "+" | "-" ] mantissa [ exponent ]  |  "inf"
//   mantissa = digits [ "." [ digits ] ]  |  "." digits
//   exponent = ( "e" | "E" ) [ "+" | "-" ] digits
// No blanks (a CSV reader trims its fields before), no hexadecimal, no "nan",
// no "infinity"; "inf" is the only way to write an infinite value and is
// accepted only where the caller allows it. A value whose magnitude overflows
// a double (1e999) is refused, not turned into inf; a non-zero value below the
// smallest normal double (2.2e-308, e.g. 1e-320) is refused, not rounded.
//
// Typical use:
//   const dualpeg::Number n = dualpeg::read_number("2.5e-3");
//   if (n.status != dualpeg::NumberStatus::Ok) ...  // say why, with echo(text)
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "dualpeg/errors.hpp"

namespace dualpeg {

enum class NumberStatus {
  Ok,         // value holds the number (±inf only when the text is "inf")
  Malformed,  // not the grammar above
  Overflow,   // grammatical, but |value| exceeds the largest double
  Underflow,  // grammatical and non-zero, but below the smallest normal double
};

struct Number {
  NumberStatus status = NumberStatus::Malformed;
  double value = 0;
};

// Reads the whole of text by the grammar above.
Number read_number(std::string_view text);

// The value when read_number succeeds and the value is finite; nullopt
// otherwise (malformed, out of range, or "inf").
std::optional<double> parse_double(std::string_view text);

// Why a number was refused, as a phrase for a message: "must be a number",
// "is too large for a double (above 1.8e308)", "is too small ... (below 2.2e-308)".
std::string_view number_problem(NumberStatus s);

// A whole number in [lo, hi] written by the grammar above, read exactly: the
// digits, the fraction and the exponent are combined in integer arithmetic,
// never through a double, so every value up to 2^64 - 1 is reachable
// ("18446744073709551615", "1e19", "2.50e3" = 2500, "-0" = 0). Throws
// InputError "WHAT must be a number (got 'TEXT')" for text outside the grammar
// and "WHAT must be a whole number from LO to HI (got 'TEXT')" for a fraction
// or a value out of [lo, hi] (whole_range_error below).
std::uint64_t parse_whole(std::string_view text, std::string_view what, std::uint64_t lo,
                          std::uint64_t hi);

// The one range of every sample count, whatever reads it (--samples of
// tolerance, states, envelope and verify, a study file's samples, Python's
// samples=): at most 2^53. Why: a count is reported in JSON, whose readers
// commonly hold numbers as doubles, and divided as a double (k/n, Wilson
// intervals); up to 2^53 every count is exact there, beyond it neither is.
// (Above 2^64 - 4096 the sample loop's chunk count also wrapped to an empty
// run.) A command whose time or memory grows with the count passes its own
// smaller cap as hi.
inline constexpr std::uint64_t kMaxSamples = std::uint64_t{1} << 53;
// Throws whole_range_error(what, lo, hi, n) unless lo <= n <= hi <= kMaxSamples.
void check_samples(std::uint64_t n, std::string_view what, std::uint64_t lo = 1,
                   std::uint64_t hi = kMaxSamples);
// The one message of a count out of range: "WHAT must be a whole number from
// LO to HI (got GOT)", HI = kMaxSamples shown with "(2^53)".
InputError whole_range_error(std::string_view what, std::uint64_t lo, std::uint64_t hi,
                             std::string_view got);

// A user string made safe to quote in a one-line message or a terminal: C0
// controls and DEL shown as \xNN, the C1 controls U+0080–U+009F as \uNNNN, a
// byte that is not well-formed UTF-8 as \xNN; cut to at most max_chars
// characters (never inside one) with "…(N bytes)".
std::string echo(std::string_view text, std::size_t max_chars = 40);

}  // namespace dualpeg
