#include "dualpeg/io/wrench_csv.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fmt/format.h>
#include <unistd.h>
#include <utility>

#include "dualpeg/errors.hpp"
#include "dualpeg/parse.hpp"

namespace dualpeg::io {
namespace {

constexpr const char* kColumns[] = {"fx", "fz", "m"};

std::string_view trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

bool same_name(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) == y;
         });
}

// Splits into out (reused: no allocation once it has grown); false for an
// unterminated quote.
bool split_into(std::string_view row, std::vector<std::string_view>& out) {
  out.clear();
  std::size_t i = 0;
  while (true) {
    // One field from i to the next comma outside quotes.
    std::size_t j = i;
    bool quoted = false;
    while (j < row.size() && (quoted || row[j] != ',')) {
      if (row[j] == '"') quoted = !quoted;
      ++j;
    }
    if (quoted) return false;
    std::string_view field = trim(row.substr(i, j - i));
    if (field.size() >= 2 && field.front() == '"' && field.back() == '"')
      field = field.substr(1, field.size() - 2);  // a number never holds a quote: "" stays and fails
    out.push_back(field);
    if (j >= row.size()) return true;
    i = j + 1;
  }
}

thread_local std::vector<std::string_view> t_fields;

}  // namespace

std::optional<std::vector<std::string_view>> split_fields(std::string_view row) {
  std::vector<std::string_view> out;
  if (!split_into(row, out)) return std::nullopt;
  return out;
}

WrenchCsvReader::WrenchCsvReader(std::string source_name) : source_(std::move(source_name)) {}

std::optional<WrenchRow> WrenchCsvReader::line(std::string_view raw) {
  ++line_no_;
  if (line_no_ == 1 && raw.substr(0, 3) == "\xEF\xBB\xBF") raw.remove_prefix(3);  // UTF-8 BOM
  const std::string_view row = trim(raw);
  if (row.empty()) return std::nullopt;
  auto& fields = t_fields;
  const bool split = split_into(row, fields);
  if (!std::exchange(seen_first_, true) && split && !fields.empty() &&
      read_number(fields[0]).status == NumberStatus::Malformed) {
    // A header row: find each column, once.
    for (int c = 0; c < 3; ++c) {
      std::optional<std::size_t> at;
      for (std::size_t f = 0; f < fields.size(); ++f) {
        if (!same_name(fields[f], kColumns[c])) continue;
        if (at)
          throw InputError(fmt::format("{}:{}: header names column '{}' twice (fields {} and {})",
                                       echo(source_, 200), line_no_, kColumns[c], *at + 1, f + 1));
        at = f;
      }
      if (!at)
        throw InputError(fmt::format("{}:{}: header has no column '{}' (expected fx,fz,m)", echo(source_, 200),
                                     line_no_, kColumns[c]));
      column_[static_cast<std::size_t>(c)] = *at;
    }
    needed_ = *std::max_element(column_.begin(), column_.end()) + 1;
    return std::nullopt;
  }
  WrenchRow r;
  r.line = line_no_;
  if (!split) {
    r.error = "unterminated double quote";
    return r;
  }
  for (int c = 0; c < 3; ++c) {
    const std::size_t col = column_[static_cast<std::size_t>(c)];
    if (col >= fields.size()) continue;
    const Number n = read_number(fields[col]);
    if (n.status == NumberStatus::Ok && std::isfinite(n.value)) {
      r.wrench(c) = n.value;
      r.read[static_cast<std::size_t>(c)] = true;
      r.text[static_cast<std::size_t>(c)] = fields[col];
    } else if (r.error.empty()) {
      r.error = n.status == NumberStatus::Ok
                    ? fmt::format("{} must be finite (got '{}')", kColumns[c], echo(fields[col]))
                    : fmt::format("{} {} (got '{}')", kColumns[c], number_problem(n.status), echo(fields[col]));
    }
  }
  if (fields.size() < needed_ && r.error.empty())
    r.error = fmt::format("has {} field(s), expected at least {}", fields.size(), needed_);
  return r;
}

LineReader::LineReader(int fd, std::string source_name, std::function<void()> before_wait,
                       std::size_t max_line)
    : fd_(fd),
      source_(std::move(source_name)),
      before_wait_(std::move(before_wait)),
      max_line_(max_line),
      buf_(std::max<std::size_t>(2 * max_line + 1, 1 << 20)) {}

bool LineReader::next(std::string_view& line) {
  while (true) {
    const char* start = buf_.data() + begin_;
    const auto* nl = static_cast<const char*>(std::memchr(start, '\n', end_ - begin_));
    if (nl || (eof_ && end_ > begin_)) {
      const std::size_t len = nl ? static_cast<std::size_t>(nl - start) : end_ - begin_;
      ++line_no_;
      if (len > max_line_)
        throw InputError(fmt::format("{}:{}: line longer than {} bytes: not a wrench CSV row", echo(source_, 200),
                                     line_no_, max_line_));
      line = std::string_view(start, len);
      begin_ += nl ? len + 1 : len;
      return true;
    }
    if (eof_) return false;
    if (end_ - begin_ > max_line_)
      throw InputError(fmt::format("{}:{}: line longer than {} bytes: not a wrench CSV row", echo(source_, 200),
                                   line_no_ + 1, max_line_));
    // Keep the partial line, read more behind it.
    std::memmove(buf_.data(), buf_.data() + begin_, end_ - begin_);
    end_ -= begin_;
    begin_ = 0;
    if (before_wait_) before_wait_();
    ssize_t n;
    do n = ::read(fd_, buf_.data() + end_, buf_.size() - end_);
    while (n < 0 && errno == EINTR);
    if (n < 0) throw InputError(fmt::format("cannot read {}: {}", echo(source_, 200), std::strerror(errno)));
    if (n == 0) eof_ = true;
    end_ += static_cast<std::size_t>(n > 0 ? n : 0);
  }
}

std::string wrench_problem(const Eigen::Vector3d& w, double r) {
  if (w(1) != 0 && std::abs(w(1)) < kMinAbsFz)
    return fmt::format("|fz| = {} is below the floor {} (X = Fx/Fz would not be a number)",
                       std::abs(w(1)), kMinAbsFz);
  if (w(1) > 0 && (!std::isfinite(w(0) / w(1)) || !std::isfinite(w(2) / (r * w(1)))))
    return fmt::format("fz = {} is too small against fx = {} and m = {}: X = Fx/Fz or Y = M/(r Fz) overflows",
                       w(1), w(0), w(2));
  return "";
}

std::vector<WrenchRow> parse_wrench_csv(std::string_view text, const std::string& source_name) {
  std::vector<WrenchRow> rows;
  WrenchCsvReader reader(source_name);
  std::size_t start = 0;
  while (start < text.size()) {
    auto nl = text.find('\n', start);
    if (nl == std::string_view::npos) nl = text.size();
    if (nl - start > kMaxCsvLineBytes)
      throw InputError(fmt::format("{}: line longer than {} bytes: not a wrench CSV row", echo(source_name, 200),
                                   kMaxCsvLineBytes));
    if (auto row = reader.line(text.substr(start, nl - start))) rows.push_back(std::move(*row));
    start = nl + 1;
  }
  return rows;
}

}  // namespace dualpeg::io
