// The C++ side of the SymPy comparison (benchmarks/sympy_check.py):
//   symbolic_check DIR                 one cold run of `dualpeg verify`'s symbolic
//                                      part; prints {"load_s", "check_s", "steps"}
//   symbolic_check DIR --verdicts FILE also writes every step's verdict (JSON)
//   symbolic_check DIR --verdicts-only one cold run without the search for the
//                                      slip behind each failure (the work the
//                                      SymPy port does: verdicts only)
//   symbolic_check --sites FILE        writes lib's contact sites of every mode
//                                      and tilt (what the SymPy script builds on)
// Times are steady_clock around the calls only (process start-up excluded).
#include <fmt/format.h>

#include <chrono>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "dualpeg/contacts.hpp"
#include "dualpeg/verify/checker.hpp"

using namespace dualpeg;
using nlohmann::json;

namespace {

json form(const PositionForm& f) { return {{"Sp", f.sp}, {"r1", f.r1}, {"r2", f.r2}, {"l", f.l}}; }

json sites() {
  json out = json::object();
  for (Mode m : kAllModes) {
    json mode = json::object();
    for (Tilt t : {Tilt::Plus, Tilt::Minus}) {
      json cs = json::array();
      for (const auto& c : mode_contacts(m, t))
        cs.push_back({{"name", std::string(c.name)},
                      {"x", form(x_form(c))},
                      {"z", form(z_form(c))},
                      {"n", normal_x(c)},
                      {"tied_to", c.tied_to},
                      {"ratio", c.ratio == Ratio::K ? "k" : c.ratio == Ratio::Q ? "q" : ""}});
      mode[std::string(1, tilt_sign(t))] = cs;
    }
    out[std::string(mode_section(m))] = mode;
  }
  return out;
}

json opt(const std::optional<bool>& b) { return b ? json(*b) : json(nullptr); }

void write(const std::string& path, const json& j) {
  std::ofstream(path) << j.dump(1) << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  if (args.size() == 2 && args[0] == "--sites") {
    write(args[1], sites());
    return 0;
  }
  if (args.empty()) {
    std::cerr << "usage: symbolic_check DIR [--verdicts FILE | --verdicts-only] | --sites FILE\n";
    return 2;
  }
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  const auto files = verify::load_derivations(args[0]);
  const auto t1 = clock::now();
  const bool verdicts_only = args.size() == 2 && args[1] == "--verdicts-only";
  const auto rep = verify::check(files, {.explain_failures = !verdicts_only});
  const auto t2 = clock::now();
  if (args.size() == 3 && args[1] == "--verdicts") {
    json v = json::object();
    for (const auto& s : rep.steps)
      v[s.id] = {{"holds", s.holds},
                 {"follows", opt(s.follows)},
                 {"corrected_holds", opt(s.corrected_holds)},
                 {"inheritance", verify::inheritance_name(s.inheritance)}};
    write(args[2], v);
  }
  const auto sec = [](auto a, auto b) { return std::chrono::duration<double>(b - a).count(); };
  std::cout << json{{"load_s", sec(t0, t1)}, {"check_s", sec(t1, t2)},
                    {"steps", rep.steps.size()}}
                   .dump()
            << "\n";
  return 0;
}
