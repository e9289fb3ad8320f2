// dualpeg io — the pieces of a study file's reader that both kinds of study
// use (tolerance_study.cpp: two pegs, tolerance_row_study.cpp: a row): where a
// key is, numbers, laws and whole numbers read from TOML, and a law as JSON.
// Internal to dualpeg_io.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <toml++/toml.h>

#include "dualpeg/errors.hpp"
#include "dualpeg/tolerance.hpp"
#include "dualpeg/tolerance_laws.hpp"

namespace dualpeg::io::study_toml {

// Where an error is: "FILE:LINE: key".
struct At {
  const std::string* source;
  std::uint32_t line;
  std::string key;
  InputError error(const std::string& what) const;
};

double number_of(const toml::node& node, const At& at, std::string_view what);
// One input: a number (fixed), or a table with dist = fixed | normal | uniform | band
// (tolerance_study.hpp's file comment); validated, errors at `at`.
Distribution read_law(const toml::node& node, const At& at);
// A whole number in [lo, hi]: an integer, a whole float up to 2^53 or a string of the number grammar.
std::uint64_t whole_of(const toml::node& node, const At& at, std::uint64_t lo, std::uint64_t hi);
// The text with a bare top-level `seed`/`samples` beyond TOML's integers on `line`
// quoted, or nullopt when the line is not of that form.
std::optional<std::string> quote_wide_count(std::string_view text, std::uint32_t line);
// A study file's table: the TOML parsed, a seed or sample count beyond TOML's
// integers quoted first (quote_wide_count); InputError "FILE:LINE: malformed
// TOML: ..." otherwise.
toml::table parse_table(std::string_view text, const std::string& source_name);
// {"dist", "given_as", parameters}.
nlohmann::json law_json(const Distribution& d);

}  // namespace dualpeg::io::study_toml

namespace dualpeg::io {
// The two-peg study of a parsed table (tolerance_study.cpp; parse_study_toml parses, then this).
Study parse_study_table(const toml::table& table, const std::string& source_name);
}  // namespace dualpeg::io
