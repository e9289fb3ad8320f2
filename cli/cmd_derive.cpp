// dualpeg derive — the sliding line of a user's own contact set, derived
// symbolically with the checker's machinery (verify/model.hpp): a single peg, a
// third peg, another tilt. Contacts file (TOML):
//   name = "single peg (Whitney)"
//   [[contact]]
//   name = "f1"        # any name, unique
//   x = "-r"           # position p_OC in the frame of docs/design.md (z down)
//   z = "-l"
//   n = 1              # normal direction along x: 1 or -1
//   tied_to = "f1"     # optional: this force = ratio · that force
//   ratio = "k"
// The format and its rules: verify/contact_set.hpp.
#include <fmt/format.h>

#include <iostream>

#include "dualpeg/errors.hpp"
#include "dualpeg/io/files.hpp"
#include "dualpeg/parse.hpp"
#include "dualpeg/verify/contact_set.hpp"
#include "support/command.hpp"
#include "support/output.hpp"

namespace dualpeg::cli {
namespace {

struct DeriveOptions {
  std::string contacts, out = "-";
};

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
  OutputPlan plan;  // the destination first: a bad --out is exit 2 before any work
  plan.add_input("--contacts", o.contacts);
  plan.add("--out", o.out);
  plan.check();
  const verify::ContactSet set = verify::parse_contact_set_toml(io::read_file(o.contacts), o.contacts);
  const std::string& name = set.name;
  const auto& cs = set.contacts;
  const auto& s = verify::symbols();
  // The set's own faults (too many independent forces, a line not linear in
  // X) are the user's: name the file.
  const auto line_of = [&](const std::vector<verify::SymbolicContact>& c) {
    try {
      return verify::sliding_line(c, s.r);
    } catch (const InputError& e) {
      throw InputError(fmt::format("{}:1: {}", o.contacts, e.what()));
    }
  };
  const verify::SymbolicLine plus = line_of(cs);
  const verify::SymbolicLine minus = line_of(verify::mirror_x(cs));
  std::string out = fmt::format("{}: X = Fx/Fz, Y = M/(r Fz), lambda = l/(2 r mu), moments ccw "
                                "(x right, z down)\n",
                                echo(name, name.size()));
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
