// dualpeg io — the wrench CSV reader of `dualpeg classify --csv`, streamed.
//
// Columns fx, fz, m (any order, names case-insensitive, other columns ignored,
// when a header row names them; without a header the first three columns in
// that order). Spreadsheet exports are read as written: a UTF-8 byte-order
// mark, CRLF line ends, blanks around fields and double-quoted fields
// ("1.5"). A header naming fx, fz or m twice is refused. Blank lines are
// skipped. A row that cannot be read (too few fields, a field that is not a
// number by the one grammar of dualpeg/parse.hpp) is returned with its error
// and line number, so one bad measurement does not lose the rest.
//
// The reader holds one line at a time: memory does not grow with the input,
// and a row is available as soon as its line has arrived (a pipe from a
// sensor logger works). A line longer than kMaxCsvLineBytes stops the reading
// with an InputError (such a "line" is not a wrench row: /dev/zero, a binary
// file).
//
// Typical use:
//   WrenchCsvReader csv("w.csv");
//   LineReader lines(fd, "w.csv");
//   std::string_view line;
//   while (lines.next(line))
//     if (auto row = csv.line(line)) ... row->error.empty() ? classify : report
#pragma once

#include <Eigen/Core>
#include <array>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace dualpeg::io {

inline constexpr std::size_t kMaxCsvLineBytes = 65536;
// The smallest |Fz| a row may have (other than 0, "no insertion force"):
// below it X = Fx/Fz overflows a double for any |Fx| above 1e8.
inline constexpr double kMinAbsFz = 1e-300;

struct WrenchRow {
  long line = 0;                            // 1-based line number in the input
  Eigen::Vector3d wrench = Eigen::Vector3d::Zero();  // the fields that were read
  std::array<bool, 3> read{};               // which of fx, fz, m were read
  // The text of each field that was read (a number by the grammar), valid
  // until the reader's next line() call: echoed as written, not reformatted.
  std::array<std::string_view, 3> text{};
  std::string error;                        // why the row cannot be classified; empty if it can
};

// The comma-separated fields of one row: blanks around each trimmed, double
// quotes around a field removed ("" inside stands for one quote). nullopt for
// an unterminated quote.
std::optional<std::vector<std::string_view>> split_fields(std::string_view row);

// Turns lines into rows; remembers the header.
class WrenchCsvReader {
 public:
  explicit WrenchCsvReader(std::string source_name);
  // One line (without its '\n'; a trailing '\r' is dropped). nullopt for a
  // blank line or the header. Throws InputError "SOURCE:LINE: ..." for a header
  // without fx, fz or m, or naming one twice.
  std::optional<WrenchRow> line(std::string_view raw);

 private:
  std::string source_;
  long line_no_ = 0;
  bool seen_first_ = false;
  std::array<std::size_t, 3> column_{0, 1, 2};
  std::size_t needed_ = 3;  // fields a row must have
};

// Reads lines from a file descriptor with a fixed buffer. before_wait, when
// set, is called before each read that may block (to flush output that
// answers the lines read so far). Throws InputError naming the source for a
// read error or a line longer than max_line.
class LineReader {
 public:
  LineReader(int fd, std::string source_name, std::function<void()> before_wait = {},
             std::size_t max_line = kMaxCsvLineBytes);
  // The next line (without '\n'), valid until the next call; false at the end.
  bool next(std::string_view& line);

 private:
  int fd_;
  std::string source_;
  std::function<void()> before_wait_;
  std::size_t max_line_;
  std::vector<char> buf_;
  std::size_t begin_ = 0, end_ = 0;
  long line_no_ = 0;
  bool eof_ = false;
};

// Why a wrench cannot be classified ("" when it can): |fz| below kMinAbsFz
// (but not 0), or X = Fx/Fz, Y = M/(r Fz) not finite.
std::string wrench_problem(const Eigen::Vector3d& w, double r);

// Every row of a whole text (tests, fuzzer): the same reader over a string.
std::vector<WrenchRow> parse_wrench_csv(std::string_view text, const std::string& source_name);

}  // namespace dualpeg::io
