// dualpeg — reading a number from text, the one way every reader does it.
#pragma once

#include <optional>
#include <string_view>

namespace dualpeg {

// The whole of text as a double, by strtod's rules ("inf" and "nan" are read
// and left for the caller to judge); nullopt for empty text, leading blanks,
// or anything after the number.
std::optional<double> parse_double(std::string_view text);

}  // namespace dualpeg
