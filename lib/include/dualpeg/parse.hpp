// dualpeg — reading a number from text: the one grammar every reader uses
// (command-line flags, ranges, lists, wrench CSV fields).
//
// The grammar (README "Numbers"), nothing else:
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

#include <optional>
#include <string>
#include <string_view>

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

// A user string made safe to quote in a one-line message: control characters
// shown as \xNN, and cut to at most max_chars characters with "…(N bytes)".
std::string echo(std::string_view text, std::size_t max_chars = 40);

}  // namespace dualpeg
