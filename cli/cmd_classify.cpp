// dualpeg classify — does a measured wrench (Fx, Fz, M) slide or jam?
// The wrench is normalised to (X, Y) = (Fx/Fz, M/(r·Fz)) and placed in the
// mode's jamming diagram (Whitney's reading, docs/design.md): inside the slide
// region it slides, outside it jams, within --tol of an edge it is on the
// boundary. The margin is the signed distance to the nearest edge, > 0 inside.
//
// With --parts FILE --depth L (any number of pegs) the region is that of the
// state the row reaches at L for --tilt-sign (`dualpeg diagram --parts`,
// row_diagram.hpp), M taken at P's origin and normalised by the pegs' mean
// radius; the wedging is the exact contacts'. The guaranteed region over
// ranges (--k-range, --q-range, --mu-range) is the paper modes' and is refused there.
#include <cerrno>
#include <charconv>
#include <cstring>
#include <fcntl.h>
#include <fmt/format.h>
#include <iostream>
#include <sys/stat.h>
#include <unistd.h>

#include "dualpeg/diagram.hpp"
#include "dualpeg/envelope.hpp"
#include "dualpeg/errors.hpp"
#include "dualpeg/io/json.hpp"
#include "dualpeg/io/wedging_report.hpp"
#include "dualpeg/io/wrench_csv.hpp"
#include "dualpeg/parse.hpp"
#include "support/command.hpp"
#include "support/options.hpp"
#include "support/output.hpp"
#include "support/parts_mode.hpp"
#include "support/sensor_csv.hpp"

namespace dualpeg::cli {
namespace {

struct ClassifyOptions {
  ModeOptions mode;
  GeometryOptions geometry;
  RatioOptions ratios;
  std::string parts;
  std::optional<double> depth;
  std::string k_range, q_range, mu_range;  // envelope.hpp: the guaranteed region
  std::string wrench, csv, out = "-", json;
  double tolerance = 1e-9;
};

Eigen::Vector3d parse_wrench(const std::string& text, double r) {
  const auto n = parse_numbers(text, "--wrench", {"FX", "FZ", "M"}, 3);
  const Eigen::Vector3d w{n[0], n[1], n[2]};
  if (const std::string why = wrench_problem(w, r); !why.empty()) throw InputError("--wrench: " + why);
  return w;
}

std::string describe(const Verdict& v) {
  if (v.status == Status::NoInsertionForce) return "no-insertion-force (Fz <= 0: not classified)";
  if (!v.margin) return fmt::format("jam (X = {:.6g}, Y = {:.6g}; the slide region is empty)", v.x, v.y);
  return fmt::format("{} (X = {:.6g}, Y = {:.6g}, margin {:+.6g})", status_name(v.status), v.x, v.y,
                     *v.margin);
}

void append(fmt::memory_buffer& b, std::string_view s) { b.append(s.data(), s.data() + s.size()); }

// A number to 10 significant digits ("%.10g", by std::to_chars), then a comma.
void append_number(fmt::memory_buffer& b, double v, bool comma = true) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 10);
  b.append(buf, res.ptr);
  if (comma) b.push_back(',');
}

// Classifies every row of a wrench CSV as it arrives ("-" = stdin) and writes
// each verdict out; memory does not grow with the input (wrench_csv.hpp).
// Rows that cannot be read are reported on stderr (the first 20; then only
// counted) and marked "invalid", with only the fields that were numbers echoed
// (so no text of the input reaches a spreadsheet cell); the others are still
// classified.
void classify_csv(const std::string& path, const std::string& out_path, const Region& region,
                  double r, double tol) {
  const bool from_stdin = path == "-";
  const std::string name = from_stdin ? "standard input" : path;
  const int fd = from_stdin ? STDIN_FILENO : ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw InputError(fmt::format("cannot read {}: {}", echo(path, 200), std::strerror(errno)));
  struct FdCloser {
    int fd;
    bool own;
    ~FdCloser() { if (own) ::close(fd); }
  } closer{fd, !from_stdin};
  struct stat st {};
  if (::fstat(fd, &st) == 0 && S_ISDIR(st.st_mode))
    throw InputError(fmt::format("cannot read {}: it is a directory", echo(path, 200)));

  OutputFile out(out_path);
  out.write("fx,fz,m,x,y,status,margin\n");
  WrenchCsvReader reader(name);
  LineReader lines(fd, name, [&out] { out.flush(); });
  fmt::memory_buffer row_text;
  long invalid = 0, reported = 0;
  const auto report = [&](long line, const std::string& why) {
    if (++reported <= 20) std::cerr << fmt::format("dualpeg: {}:{}: {}\n", echo(name, 200), line, why);
  };
  std::string_view line;
  while (lines.next(line)) {
    auto row = reader.line(line);
    if (!row) continue;
    const Eigen::Vector3d& w = row->wrench;
    if (row->error.empty()) row->error = wrench_problem(w, r);
    row_text.clear();
    // fx, fz, m as they were written (numbers by the grammar: no other text
    // of the input reaches a cell), then the verdict.
    for (int c = 0; c < 3; ++c) {
      const std::string_view t = row->text[static_cast<std::size_t>(c)];
      row_text.append(t.data(), t.data() + t.size());
      row_text.push_back(',');
    }
    if (!row->error.empty()) {
      report(row->line, row->error);
      ++invalid;
      append(row_text, ",,invalid,\n");
    } else {
      const Verdict v = classify(region, r, w, tol);
      if (v.status == Status::NoInsertionForce) {
        report(row->line, fmt::format("fz = {} <= 0: no insertion force, not classified", w(1)));
        append(row_text, ",,");
        append(row_text, status_name(v.status));
        append(row_text, ",\n");
      } else {
        append_number(row_text, v.x);
        append_number(row_text, v.y);
        append(row_text, status_name(v.status));
        row_text.push_back(',');
        if (v.margin) append_number(row_text, *v.margin, /*comma=*/false);
        row_text.push_back('\n');
      }
    }
    out.write(std::string_view(row_text.data(), row_text.size()));
  }
  out.commit();
  if (reported > 20) std::cerr << fmt::format("dualpeg: ({} further messages not shown)\n", reported - 20);
  if (invalid > 0) std::cerr << fmt::format("dualpeg: {} row(s) of {} could not be read\n", invalid, echo(name, 200));
}

// The wrench of --wrench (zero when the verdicts come from a file).
Eigen::Vector3d wrench_of(const ClassifyOptions& o, double r) {
  return o.wrench.empty() ? Eigen::Vector3d::Zero() : parse_wrench(o.wrench, r);
}

// What a verdict needs: the region, the moment radius, the wedging and the
// JSON's keys before the verdict.
struct Basis {
  Region region;
  double r = 0;
  ModeWedging wedging;
  Friction wedge_friction;  // the friction the wedging is judged at
  bool exact_contacts = false;
  nlohmann::json head;
};

// The dual-peg options: the mode (given, or with holes the parts'), its region
// for the ratios or the guaranteed one over ranges, and its wedging.
Basis pair_basis(const ClassifyOptions& o) {
  const ResolvedParts parts = resolve_mode_and_parts(o.mode, o.geometry);
  const Mode mode = parts.mode;
  const Geometry g = parts.g;
  Basis b;
  b.r = g.r();
  b.wedge_friction = g.friction;  // wedging at the largest friction the options allow
  if (!o.k_range.empty()) {
    ParameterBox box;
    box.k = parse_range(o.k_range, "--k-range", RangeKind::ForceRatio);
    if (!o.q_range.empty()) box.q = parse_range(o.q_range, "--q-range", RangeKind::ForceRatio);
    if (!o.mu_range.empty()) box.mu = parse_range(o.mu_range, "--mu-range", RangeKind::Friction);
    if (box.mu) b.wedge_friction.mu = box.mu->hi;
    b.region = guaranteed_region(mode, g, box).region;
  } else {
    b.region = jamming_region(mode, g, resolve_ratios(o.ratios, mode));
  }
  b.exact_contacts = parts.exact_wedging && b.wedge_friction.mu == g.friction.mu;
  b.wedging = b.exact_contacts ? *parts.exact_wedging  // the parts' exact contacts
                               : mode_wedging(mode, Geometry{g, b.wedge_friction, g.l});
  b.head = {{"mode", mode_name(mode)}};
  return b;
}

// --parts: the state the row reaches (row_diagram.hpp), its exact contacts' wedging.
Basis row_basis(const ClassifyOptions& o) {
  for (const auto& [flag, range] : {std::pair{"--k-range", &o.k_range}, std::pair{"--q-range", &o.q_range},
                                    std::pair{"--mu-range", &o.mu_range}})
    if (!range->empty())
      throw InputError(fmt::format("{} is for the dual-peg options: the guaranteed region over ranges is "
                                   "written for the paper's modes, not for --parts",
                                   flag));
  const ResolvedRow row = resolve_row_state(o.mode, o.parts, o.geometry, o.depth, o.ratios);
  Basis b;
  b.region = row.diagram.region;
  b.r = row.diagram.r;
  b.wedging = row.exact_wedging;
  b.wedge_friction = row.parts.friction;
  b.exact_contacts = true;
  b.head = {{"mode", row.diagram.mode ? nlohmann::json(mode_name(*row.diagram.mode)) : nlohmann::json(nullptr)},
            {"state", row.state_text},
            {"r", b.r}};
  return b;
}

void add_classify(CLI::App& app) {
  auto o = std::make_shared<ClassifyOptions>();
  auto* cmd = app.add_subcommand("classify", "does a wrench (Fx, Fz, M) slide or jam?");
  add_mode_options(*cmd, o->mode);
  add_geometry_options(*cmd, o->geometry);
  add_ratio_options(*cmd, o->ratios);
  auto* wrench = cmd->add_option("--wrench", o->wrench, "the wrench at O: FX,FZ,M")->type_name("FX,FZ,M");
  auto* csv = cmd->add_option("--csv", o->csv, "classify every row of a CSV (columns fx,fz,m; - = stdin), streamed")
                  ->type_name("FILE|-");
  wrench->excludes(csv);
  auto* out = cmd->add_option("--out", o->out, "where the classified CSV goes (default stdout)")->type_name("FILE|-");
  auto* json = cmd->add_option("--json", o->json, "write the verdict on --wrench as JSON")->type_name("FILE|-");
  // --sensor FILE: a 6-axis F/T log moved to O first (support/sensor_csv.hpp).
  auto sensor = std::make_shared<SensorCsvOptions>();
  add_sensor_options(*cmd, *sensor)->excludes(wrench)->excludes(csv)->excludes(json);
  cmd->add_option_function<std::string>(
         "--tol",
         [o](const std::string& text) {
           o->tolerance = parse_number(text, "--tol");
           if (o->tolerance < 0) throw InputError(fmt::format("--tol must be >= 0 (got '{}')", text));
         },
         "boundary tolerance in (X, Y) units (default 1e-9)")
      ->type_name("TOL");
  // Ranges instead of single ratios: classify against the guaranteed region
  // (slides for every admissible k, q, mu; envelope.hpp), margin included.
  auto* k_range = cmd->add_option("--k-range", o->k_range, "classify against the region guaranteed for all k in LO:HI")
                      ->type_name("LO:HI");
  auto* q_range = cmd->add_option("--q-range", o->q_range, "with --k-range: q in LO:HI (four-point)")
                      ->type_name("LO:HI");
  auto* mu_range = cmd->add_option("--mu-range", o->mu_range, "with --k-range: mu in LO:HI")
                       ->type_name("LO:HI");
  add_parts_options(*cmd, o->parts, o->depth);
  q_range->needs(k_range);
  mu_range->needs(k_range);
  for (const char* single : {"--k", "--q"})
    if (auto* opt = cmd->get_option_no_throw(single)) k_range->excludes(opt);
  cmd->callback([o, out, json, sensor] {
    if (o->wrench.empty() && o->csv.empty() && sensor->file.empty())
      throw InputError("give --wrench FX,FZ,M, --csv FILE or --sensor FILE");
    const bool rows = !o->csv.empty() || !sensor->file.empty();  // verdicts go to --out
    // Options that would be ignored are refused.
    if (!o->csv.empty() && json->count() > 0)
      throw InputError("--json is for --wrench; with --csv the verdicts go to --out (CSV)");
    if (!rows && out->count() > 0)
      throw InputError("--out is for --csv; with --wrench use --json FILE (or read stdout)");
    OutputPlan plan;
    plan.add_input("--geometry", o->geometry.file);
    plan.add_input("--parts", o->parts);
    plan.add_input("--csv", o->csv);
    plan.add_input("--sensor", sensor->file);
    plan.add(rows ? "--out" : "--json", rows ? o->out : o->json);
    plan.check();
    if (o->parts.empty() && o->depth)
      throw InputError("--depth goes with --parts (the dual-peg options take the depth from --l)");
    const Basis b = o->parts.empty() ? pair_basis(*o) : row_basis(*o);
    const Region& region = b.region;
    const double r = b.r;
    const ModeWedging& wedging = b.wedging;
    const Eigen::Vector3d w = wrench_of(*o, r);
    if (wedging.possible() && (!sensor->file.empty() || !o->csv.empty()))
      std::cerr << "dualpeg: " << wedging_words(wedging, true) << "\n";
    if (!sensor->file.empty()) {
      classify_sensor_csv(*sensor, region, r, o->tolerance, o->out);
      return;
    }
    if (!o->csv.empty()) {
      classify_csv(o->csv, o->out, region, r, o->tolerance);
      return;
    }
    const Verdict v = classify(region, r, w, o->tolerance);
    if (!o->json.empty()) {
      nlohmann::json j = b.head;
      j["wrench"] = {w(0), w(1), w(2)};
      j["status"] = status_name(v.status);
      if (v.status != Status::NoInsertionForce) j["x"] = v.x, j["y"] = v.y;
      j["margin"] = v.margin ? nlohmann::json(*v.margin) : nlohmann::json(nullptr);
      j["wedging"] = wedging_json(wedging);
      j["wedging"]["mu"] = b.wedge_friction.mu;
      if (b.exact_contacts) j["wedging"]["contacts"] = "exact";
      write_output(o->json, j.dump(2) + "\n");
    }
    if (!is_standard_output(o->json))
      std::cout << describe(v) << "; " << wedging_words(wedging, v.status == Status::Slide) << "\n";
  });
}
DUALPEG_COMMAND(add_classify);

}  // namespace
}  // namespace dualpeg::cli
