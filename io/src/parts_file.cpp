#include "dualpeg/io/parts_file.hpp"

#include <fmt/format.h>
#include <cmath>
#include <map>
#include <numbers>
#include <optional>
#include <toml++/toml.h>

#include "dualpeg/errors.hpp"
#include "dualpeg/io/files.hpp"
#include "dualpeg/parse.hpp"

namespace dualpeg::io {
namespace {

constexpr std::string_view kTopKeys = "mu, [[peg]], [[hole]], name, description, source";

class Reader {
 public:
  explicit Reader(const std::string& source) : source_(source) {}

  // "FILE:LINE: " (or "FILE: " without a line).
  std::string where(std::optional<std::uint32_t> line) const {
    return line ? fmt::format("{}:{}: ", source_, *line) : fmt::format("{}: ", source_);
  }
  [[noreturn]] void fail(std::optional<std::uint32_t> line, const std::string& field,
                         const std::string& rest) const {
    throw InputError(where(line), Field{field}, rest);
  }
  [[noreturn]] void fail(std::optional<std::uint32_t> line, const std::string& message) const {
    throw InputError(where(line) + message);
  }
  // The line the field's value was read on, remembered for validate's refusals.
  void remember(const std::string& field, std::uint32_t line) { lines_.emplace(field, line); }
  std::optional<std::uint32_t> line_of(const std::string& field) const {
    const auto it = lines_.find(field);
    if (it == lines_.end()) return std::nullopt;
    return it->second;
  }

  double number(const toml::node& node, const std::string& field) {
    const std::uint32_t line = node.source().begin.line;
    if (!(node.is_floating_point() || node.is_integer())) fail(line, field, " must be a number");
    remember(field, line);
    return *node.value<double>();
  }

  // The [[peg]] or [[hole]] entries: tables whose keys are the given ones.
  template <class Each>
  void entries(const toml::node& node, std::string_view kind, std::string_view expected,
               Each&& each) {
    const toml::array* array = node.as_array();
    if (!array)
      fail(node.source().begin.line, std::string(kind),
           fmt::format(" must be an array of tables [[{}]]", kind));
    remember(std::string(kind), node.source().begin.line);
    for (std::size_t i = 0; i < array->size(); ++i) {
      const toml::node& item = (*array)[i];
      const std::string name = fmt::format("{}{}", kind, i + 1);
      const toml::table* table = item.as_table();
      if (!table) fail(item.source().begin.line, name, fmt::format(" must be a table [[{}]]", kind));
      remember(name, item.source().begin.line);
      each(i, name, *table, [&](const toml::key& key) {
        fail(key.source().begin.line, name,
             fmt::format(": unknown key '{}' (expected {})", echo(key.str()), expected));
      });
    }
  }

 private:
  const std::string& source_;
  std::map<std::string, std::uint32_t, std::less<>> lines_;
};

}  // namespace

PartsFile parse_parts_toml(std::string_view text, const std::string& source_name) {
  toml::table table;
  try {
    table = toml::parse(text, source_name);
  } catch (const toml::parse_error& e) {
    throw InputError(fmt::format("{}:{}: malformed TOML: {}", source_name, e.source().begin.line,
                                 e.description()));
  }
  Reader in(source_name);
  PartsFile out;
  std::optional<double> mu;
  // Missing keys, checked once the entries are read.
  std::vector<std::pair<std::string, std::string>> needed;  // (entry, key) not given
  for (const auto& [key, node] : table) {
    const std::uint32_t line = node.source().begin.line;
    if (key == "name" || key == "description" || key == "source") {
      if (!node.is_string()) in.fail(line, std::string(key.str()), " must be a string");
    } else if (key == "mu") {
      mu = in.number(node, "mu");
    } else if (key == "peg") {
      in.entries(node, "peg", "x, r", [&](std::size_t, const std::string& name,
                                           const toml::table& t, auto&& unknown) {
        RowPeg p;
        bool x = false, r = false;
        for (const auto& [k, v] : t) {
          if (k == "x") p.x = in.number(v, name + ".x"), x = true;
          else if (k == "r") p.r = in.number(v, name + ".r"), r = true;
          else unknown(k);
        }
        if (!x) needed.emplace_back(name, "x");
        if (!r) needed.emplace_back(name, "r");
        out.row.pegs.push_back(p);
      });
    } else if (key == "hole") {
      in.entries(node, "hole", "x, R, chamfer, chamfer_angle (degrees)",
                 [&](std::size_t, const std::string& name, const toml::table& t, auto&& unknown) {
                   RowHole h;
                   bool x = false, R = false;
                   for (const auto& [k, v] : t) {
                     if (k == "x") h.x = in.number(v, name + ".x"), x = true;
                     else if (k == "R") h.R = in.number(v, name + ".R"), R = true;
                     else if (k == "chamfer") h.chamfer.width = in.number(v, name + ".chamfer");
                     else if (k == "chamfer_angle")
                       h.chamfer.angle = in.number(v, name + ".chamfer_angle") * std::numbers::pi / 180;
                     else unknown(k);
                   }
                   if (!x) needed.emplace_back(name, "x");
                   if (!R) needed.emplace_back(name, "R");
                   out.row.holes.push_back(h);
                 });
    } else {
      in.fail(line, fmt::format("unknown key '{}' (expected {})", echo(key.str()), kTopKeys));
    }
  }
  if (!needed.empty()) {
    const auto& [entry, key] = needed.front();
    in.fail(in.line_of(entry), entry + "." + key, " is missing");
  }
  if (!mu) in.fail(std::nullopt, "mu", " is missing (the friction coefficient)");
  out.friction.mu = *mu;
  try {
    if (!std::isfinite(*mu) || !(*mu > 0))
      throw InputError(Field{"mu"}, fmt::format(" must be a finite number > 0 (got {})", *mu));
    validate(out.friction);
    validate(out.row);
  } catch (const InputError& e) {
    // validate(Row) names the entry first (row.hpp), so what() is field + rest;
    // validate(Friction) names none (its own wording): it is refused as mu.
    const std::string field = e.field().empty() ? std::string("mu") : e.field();
    const std::string rest = e.field().empty() ? ": " + std::string(e.what()) : e.spelled_as("");
    in.fail(in.line_of(field), field, rest);
  }
  return out;
}

PartsFile read_parts_file(const std::string& path) {
  return parse_parts_toml(read_file(path), path);
}

}  // namespace dualpeg::io
