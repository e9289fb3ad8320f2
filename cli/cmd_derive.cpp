// dualpeg derive — the sliding line of a user's own contact set, derived
// symbolically with the checker's machinery (verify/model.hpp): a single peg, a
// third peg, another tilt. Contacts file (TOML):
//   name = "single peg (Whitney)"
//   [[contact]]
//   name = "f1"        # f1 … f4
//   x = "-r"           # position p_OC in the frame of DESIGN.md (z down)
//   z = "-l"
//   n = 1              # normal direction along x: 1 or -1
//   tied_to = "f1"     # optional: this force = ratio · that force
//   ratio = "k"
// Expressions use the checker's names (mu l r r1 r2 Sp k q …).
#include <fmt/format.h>

#include <iostream>
#include <toml++/toml.h>

#include "dualpeg/errors.hpp"
#include "dualpeg/verify/model.hpp"
#include "support/command.hpp"
#include "support/output.hpp"

namespace dualpeg::cli {
namespace {

struct DeriveOptions {
  std::string contacts, out = "-";
};

std::vector<verify::SymbolicContact> read_contacts(const std::string& path, std::string& name) {
  toml::table root;
  try {
    root = toml::parse(read_file(path), path);
  } catch (const toml::parse_error& e) {
    throw InputError(fmt::format("{}:{}: {}", path, e.source().begin.line, e.description()));
  }
  name = root["name"].value_or(std::string("contact set"));
  const toml::array* arr = root["contact"].as_array();
  if (!arr || arr->empty()) throw InputError(fmt::format("{}:1: expected [[contact]] tables", path));
  std::vector<verify::SymbolicContact> cs;
  std::vector<std::pair<std::string, std::string>> ties;
  for (const auto& node : *arr) {
    const toml::table* t = node.as_table();
    const std::string where = fmt::format("{}:{}", path, node.source().begin.line);
    if (!t) throw InputError(where + ": expected a [[contact]] table");
    for (const auto& [k, v] : *t)
      if (k.str() != "name" && k.str() != "x" && k.str() != "z" && k.str() != "n" &&
          k.str() != "tied_to" && k.str() != "ratio")
        throw InputError(fmt::format("{}:{}: unknown key '{}' (expected name, x, z, n, tied_to, "
                                     "ratio)",
                                     path, v.source().begin.line, k.str()));
    const auto str = [&](const char* key) {
      const auto v = (*t)[key].value<std::string>();
      if (!v) throw InputError(fmt::format("{}: contact needs '{}' (a string)", where, key));
      return *v;
    };
    verify::SymbolicContact c;
    c.name = str("name");
    if (cs.size() >= 4) throw InputError(where + ": at most 4 contacts (f1 … f4)");
    c.force = verify::symbols().f[cs.size()];
    c.x = verify::parse_expr(str("x"), where);
    c.z = verify::parse_expr(str("z"), where);
    const auto n = (*t)["n"].value<int64_t>();
    if (!n || (*n != 1 && *n != -1)) throw InputError(where + ": contact needs n = 1 or n = -1");
    c.n = static_cast<int>(*n);
    if (t->contains("tied_to")) {
      ties.emplace_back(str("tied_to"), where);
      c.ratio = verify::parse_expr(str("ratio"), where);
    } else {
      ties.emplace_back("", where);
    }
    cs.push_back(c);
  }
  for (std::size_t i = 0; i < cs.size(); ++i) {
    if (ties[i].first.empty()) continue;
    for (std::size_t j = 0; j < cs.size(); ++j)
      if (cs[j].name == ties[i].first) cs[i].tied_to = static_cast<int>(j);
    if (cs[i].tied_to < 0 || cs[i].tied_to == static_cast<int>(i))
      throw InputError(fmt::format("{}: tied_to '{}' names no other contact", ties[i].second,
                                   ties[i].first));
  }
  return cs;
}

std::string line_text(const std::string& label, const verify::SymbolicLine& L) {
  using verify::to_latex;
  using verify::to_text;
  const auto& s = verify::symbols();
  if (L.vertical)
    return fmt::format("{}: X = {}\n  latex: X = {}\n", label, to_text(L.x), to_latex(L.x));
  verify::PaperTerms terms;
  terms.lambda = true;  // l written through lambda = l/(2 r mu)
  const auto lam = [&](const GiNaC::ex& e) { return verify::readable(e, terms); };
  const GiNaC::ex m = lam(L.m), c = lam(L.c);
  const GiNaC::ex lo = lam(L.at(-1 / s.mu)), hi = lam(L.at(1 / s.mu));
  const GiNaC::ex line = m * s.X + c;
  return fmt::format(
      "{}: Y = {}\n  latex: Y = {}\n  at X = -1/mu: Y = {}\n  at X = +1/mu: Y = {}\n", label,
      to_text(line), to_latex(line), to_text(lo), to_text(hi));
}

void run(const DeriveOptions& o) {
  std::string name;
  const auto cs = read_contacts(o.contacts, name);
  const auto& s = verify::symbols();
  const verify::SymbolicLine plus = verify::sliding_line(cs, s.r);
  const verify::SymbolicLine minus = verify::sliding_line(verify::mirror_x(cs), s.r);
  std::string out = fmt::format("{}: X = Fx/Fz, Y = M/(r Fz), lambda = l/(2 r mu), moments ccw "
                                "(x right, z down)\n",
                                name);
  out += line_text("as given", plus);
  out += line_text("mirrored (x -> -x)", minus);
  write_output(o.out, out);
}

void add_derive(CLI::App& app) {
  auto o = std::make_shared<DeriveOptions>();
  auto* cmd = app.add_subcommand("derive", "Derive the sliding line of your own contact set");
  cmd->add_option("--contacts", o->contacts, "Contact set (TOML)")->required();
  cmd->add_option("--out", o->out, "Output file (- = stdout)");
  cmd->callback([o] { run(*o); });
}

}  // namespace

DUALPEG_COMMAND(add_derive);

}  // namespace dualpeg::cli
