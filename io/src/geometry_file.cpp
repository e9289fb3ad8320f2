#include "dualpeg/io/geometry_file.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include "dualpeg/errors.hpp"
#include "dualpeg/io/files.hpp"

namespace dualpeg::io {

Geometry parse_geometry_toml(std::string_view text, const std::string& source_name,
                             std::optional<Holes>* holes, std::optional<double> depth) {
  toml::table table;
  try {
    table = toml::parse(text, source_name);
  } catch (const toml::parse_error& e) {
    throw InputError(fmt::format("{}:{}: malformed TOML: {}", source_name,
                                 e.source().begin.line, e.description()));
  }
  std::optional<double> mu, l, d, r1, r2, sp, sh, hole_d, hole_r1, hole_r2;
  for (const auto& [key, node] : table) {
    const auto line = node.source().begin.line;
    if ((key == "D" || key == "R1" || key == "R2") && !holes)
      throw InputError(fmt::format("{}:{}: '{}' (holes) is not used by this command", source_name,
                                   line, key.str()));
    std::optional<double>* target = key == "D"    ? &hole_d
                                    : key == "R1" ? &hole_r1
                                    : key == "R2" ? &hole_r2
                                    : key == "mu" ? &mu
                                    : key == "l"  ? &l
                                    : key == "d"  ? &d
                                    : key == "r1" ? &r1
                                    : key == "r2" ? &r2
                                    : key == "sp" ? &sp
                                    : key == "sh" ? &sh
                                                  : nullptr;
    if (key == "name" || key == "description" || key == "source") {
      if (!node.is_string())
        throw InputError(fmt::format("{}:{}: '{}' must be a string", source_name, line, key.str()));
      continue;
    }
    if (!target)
      throw InputError(fmt::format(
          "{}:{}: unknown key '{}' (expected mu, l, d or r1 and r2, sp, sh; holes D or R1 and R2)",
          source_name, line,
          key.str()));
    const auto v = node.value<double>();
    if (!v || !(node.is_floating_point() || node.is_integer()))
      throw InputError(
          fmt::format("{}:{}: '{}' must be a number", source_name, line, key.str()));
    *target = *v;
  }
  const auto need = [&](const std::optional<double>& v, const char* key) {
    if (!v) throw InputError(fmt::format("{}: missing key '{}'", source_name, key));
    return *v;
  };
  Geometry g;
  g.friction.mu = need(mu, "mu");
  g.l = depth ? *depth : need(l, "l");
  g.sp = need(sp, "sp");
  g.sh = need(sh, "sh");
  if (d) {
    if (r1 || r2)
      throw InputError(fmt::format("{}: give either d or r1 and r2, not both", source_name));
    g.r1 = g.r2 = *d / 2;
  } else {
    if (!r1 || !r2)
      throw InputError(fmt::format("{}: missing key 'd' (or both 'r1' and 'r2')", source_name));
    g.r1 = *r1;
    g.r2 = *r2;
  }
  if (hole_d && (hole_r1 || hole_r2))
    throw InputError(fmt::format("{}: give either D or R1 and R2, not both", source_name));
  if ((hole_r1 || hole_r2) && !(hole_r1 && hole_r2))
    throw InputError(fmt::format("{}: give both R1 and R2 (or D)", source_name));
  try {
    validate(g);
    if (hole_d) *holes = Holes{*hole_d / 2, *hole_d / 2};
    if (hole_r1) *holes = Holes{*hole_r1, *hole_r2};
  } catch (const InputError& e) {
    throw InputError(fmt::format("{}: {}", source_name, e.what()));
  }
  return g;
}

Geometry read_geometry_file(const std::string& path, std::optional<Holes>* holes,
                            std::optional<double> depth) {
  return parse_geometry_toml(read_file(path), path, holes, depth);
}

}  // namespace dualpeg::io
