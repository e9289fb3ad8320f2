// dualpeg CLI — the wrench CSV reader of `dualpeg classify --csv`.
//
// Columns fx, fz, m (any order when a header row names them; without a header
// the first three columns in that order). Blank lines are skipped. A row that
// does not parse becomes a RowError with its line number; the other rows are
// still returned, so one bad measurement does not lose the rest.
#pragma once

#include <Eigen/Core>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace dualpeg::cli {

struct WrenchRow {
  int line;                // 1-based line number in the file
  std::string text;        // the row as read (trimmed)
  Eigen::Vector3d wrench;  // valid when error is empty
  std::string error;       // why the row could not be read
};

// The comma-separated fields of one row, each trimmed of blanks.
std::vector<std::string> split_fields(std::string_view row);

// Throws InputError "SOURCE:LINE: ..." when a header lacks a column.
std::vector<WrenchRow> parse_wrench_csv(std::string_view text, const std::string& source_name);

}  // namespace dualpeg::cli
