#include "support/wrench_csv.hpp"

#include <algorithm>
#include <cstdlib>
#include <fmt/format.h>
#include <sstream>

#include "dualpeg/errors.hpp"
#include "dualpeg/parse.hpp"
#include "support/options.hpp"

namespace dualpeg::cli {
namespace {

std::string trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r");
  const auto e = s.find_last_not_of(" \t\r");
  return b == std::string_view::npos ? "" : std::string(s.substr(b, e - b + 1));
}

constexpr const char* kColumns[] = {"fx", "fz", "m"};

}  // namespace

std::vector<std::string> split_fields(std::string_view row) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const auto comma = row.find(',', start);
    out.push_back(trim(row.substr(start, comma == std::string_view::npos ? comma : comma - start)));
    if (comma == std::string_view::npos) return out;
    start = comma + 1;
  }
}

std::vector<WrenchRow> parse_wrench_csv(std::string_view text, const std::string& source_name) {
  std::vector<WrenchRow> rows;
  std::size_t column[3] = {0, 1, 2};
  bool first = true;
  int line_no = 0;
  std::istringstream in{std::string(text)};
  std::string raw;
  while (std::getline(in, raw)) {
    ++line_no;
    const std::string row = trim(raw);
    if (row.empty()) continue;
    const auto fields = split_fields(row);
    if (std::exchange(first, false) && !parse_double(fields[0])) {  // a header row
      for (int c = 0; c < 3; ++c) {
        const auto it = std::find(fields.begin(), fields.end(), kColumns[c]);
        if (it == fields.end())
          throw InputError(fmt::format("{}:{}: header has no column '{}' (expected fx,fz,m)",
                                       source_name, line_no, kColumns[c]));
        column[c] = static_cast<std::size_t>(it - fields.begin());
      }
      continue;
    }
    WrenchRow r{line_no, row, Eigen::Vector3d::Zero(), ""};
    try {
      for (int c = 0; c < 3; ++c) {
        if (column[c] >= fields.size())
          throw InputError(fmt::format("has {} field(s), expected at least {}", fields.size(),
                                       column[c] + 1));
        r.wrench(c) = parse_number(fields[column[c]], kColumns[c]);
      }
    } catch (const InputError& e) {
      r.error = e.what();
    }
    rows.push_back(std::move(r));
  }
  return rows;
}

}  // namespace dualpeg::cli
