#include "support/sensor_csv.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fcntl.h>
#include <fmt/format.h>
#include <iostream>
#include <sys/stat.h>
#include <unistd.h>
#include <numbers>
#include <optional>

#include "dualpeg/errors.hpp"
#include "dualpeg/io/wrench_csv.hpp"
#include "dualpeg/parse.hpp"
#include "support/options.hpp"
#include "support/output.hpp"

namespace dualpeg::cli {
namespace {

std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// "X,Y,Z" (n numbers) for an option; throws InputError naming it.
template <int N>
Eigen::Matrix<double, N, 1> parse_vector(const std::string& text, const std::string& what) {
  static_assert(N == 3 || N == 6);
  static const std::vector<std::string> names =
      N == 3 ? std::vector<std::string>{"X", "Y", "Z"}
             : std::vector<std::string>{"FX", "FY", "FZ", "TX", "TY", "TZ"};
  const auto n = parse_numbers(text, what, names, N);
  return Eigen::Map<const Eigen::Matrix<double, N, 1>>(n.data());
}

constexpr std::array<const char*, 6> kComponents = {"Fx", "Fy", "Fz", "Tx", "Ty", "Tz"};

struct Columns {
  std::array<std::size_t, 6> sample;
  std::optional<std::size_t> time;
  std::size_t needed = 0;  // fields a row must have
};

Columns find_columns(const std::vector<std::string_view>& header, const SensorCsvOptions& o,
                     const std::string& source, long line) {
  const auto parsed = split_fields(o.columns);
  if (!parsed || parsed->size() != 6)
    throw InputError(fmt::format("--sensor-columns must name six columns FX,FY,FZ,TX,TY,TZ (got '{}')",
                                 echo(o.columns)));
  std::vector<std::string> names(parsed->begin(), parsed->end());
  for (std::size_t i = 0; i < 6; ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (lower(names[i]) == lower(names[j]))
        throw InputError(fmt::format("--sensor-columns names '{}' twice (for {} and {})", echo(names[i]),
                                     kComponents[j], kComponents[i]));
  // A column read by name must be named once: with two, which one holds the
  // data is a guess.
  const auto find = [&](const std::string& name) -> std::optional<std::size_t> {
    std::optional<std::size_t> at;
    for (std::size_t i = 0; i < header.size(); ++i) {
      if (lower(std::string(header[i])) != lower(name)) continue;
      if (at)
        throw InputError(fmt::format("{}:{}: header names column '{}' twice (fields {} and {})", source, line,
                                     echo(name), *at + 1, i + 1));
      at = i;
    }
    return at;
  };
  Columns c;
  for (std::size_t i = 0; i < 6; ++i) {
    const auto at = find(names[i]);
    if (!at)
      throw InputError(fmt::format("{}:{}: header has no column '{}' ({} of the sensor; "
                                   "--sensor-columns names them)",
                                   source, line, echo(names[i]), kComponents[i]));
    c.sample[i] = *at;
    c.needed = std::max(c.needed, *at + 1);
  }
  if (o.time_column.empty()) {
    c.time = find("time");
  } else if (!(c.time = find(o.time_column))) {
    throw InputError(fmt::format("{}:{}: header has no column '{}' (--sensor-time-column names it)", source,
                                 line, echo(o.time_column)));
  }
  if (c.time) c.needed = std::max(c.needed, *c.time + 1);
  return c;
}

std::string g10(double v) { return fmt::format("{:.10g}", v); }

}  // namespace

CLI::Option* add_sensor_options(CLI::App& cmd, SensorCsvOptions& o) {
  auto* sensor = cmd.add_option("--sensor", o.file,
                                "classify every sample of a 6-axis F/T log (CSV with a header "
                                "time,Fx,Fy,Fz,Tx,Ty,Tz; - = stdin), streamed")
                     ->type_name("FILE|-");
  const auto add = [&](const char* name, std::string& target, const char* help, const char* type) {
    cmd.add_option(name, target, help)->type_name(type)->needs(sensor);
  };
  add("--sensor-columns", o.columns, "the six column names (default Fx,Fy,Fz,Tx,Ty,Tz)", "FX,FY,FZ,TX,TY,TZ");
  add("--sensor-time-column", o.time_column, "the time column, copied to the output (default: time, when the header has it)",
      "NAME");
  add("--sensor-x", o.x_axis, "the sensor axis along the diagram's +x (default +x)", "+x|-x|+y|-y|+z|-z");
  add("--sensor-z", o.z_axis, "the sensor axis along the pegs' axis +z, down/insertion (default +z)",
      "+x|-x|+y|-y|+z|-z");
  add("--sensor-rotation", o.rotation_deg, "the sensor's turn about the pegs' axis, degrees (default 0)", "DEG");
  add("--sensor-offset", o.offset, "the sensor origin is D above the tips' midpoint on the pegs' axis", "D");
  add("--sensor-origin", o.origin, "the sensor origin from O in the pegs' frame (x right, z down)", "X,Y,Z");
  add("--sensor-reports", o.reports, "the force on the tool or by the tool (default on-tool)", "on-tool|by-tool");
  add("--tool-mass", o.mass, "tool mass for gravity compensation, kg (default 0: none)", "KG");
  add("--tool-com", o.center_of_mass, "tool centre of mass in the pegs' frame (default 0,0,0)", "X,Y,Z");
  add("--gravity", o.gravity, "gravity direction in the pegs' frame (default 0,0,1: down the pegs)", "X,Y,Z");
  add("--torque-unit", o.torque_unit, "torque unit of the log (default N*m)", "N*m|N*mm");
  add("--length-unit", o.length_unit, "length unit of the geometry and the offsets (default mm)", "mm|m");
  add("--bias", o.bias, "subtract this sample first (sensor frame, the log's units)", "FX,FY,FZ,TX,TY,TZ");
  auto* n = cmd.add_option_function<std::string>(
                    "--bias-samples",
                    [&o](const std::string& s) { o.bias_samples = parse_count(s, "--bias-samples", 0, 1'000'000'000); },
                    "the bias is the mean of the first N rows (0 to 1000000000)")
                ->type_name("N")
                ->needs(sensor);
  if (auto* b = cmd.get_option_no_throw("--bias")) n->excludes(b);
  if (auto* off = cmd.get_option_no_throw("--sensor-offset"))
    if (auto* orig = cmd.get_option_no_throw("--sensor-origin")) off->excludes(orig);
  return sensor;
}

SensorModel resolve_sensor_model(const SensorCsvOptions& o) {
  SensorModel m;
  m.pose.x_axis = parse_sensor_axis(o.x_axis, "--sensor-x");
  m.pose.z_axis = parse_sensor_axis(o.z_axis, "--sensor-z");
  m.pose.rotation = parse_number(o.rotation_deg, "--sensor-rotation") * std::numbers::pi / 180;
  if (!o.offset.empty()) m.pose.origin = {0, 0, -parse_number(o.offset, "--sensor-offset")};
  if (!o.origin.empty()) m.pose.origin = parse_vector<3>(o.origin, "--sensor-origin");
  m.convention = parse_force_convention(o.reports, "--sensor-reports");
  m.gravity.mass = parse_number(o.mass, "--tool-mass");
  if (m.gravity.mass < 0) throw InputError(fmt::format("--tool-mass must be >= 0 (got '{}')", o.mass));
  m.gravity.center_of_mass = parse_vector<3>(o.center_of_mass, "--tool-com");
  m.gravity.direction = parse_vector<3>(o.gravity, "--gravity");
  if (const std::string why = tool_weight_problem(m.gravity); !why.empty())
    throw InputError(fmt::format("--tool-mass {} (with --tool-com): {}", echo(o.mass), why));
  if (m.gravity.mass > 0 && m.gravity.direction.norm() == 0)
    throw InputError("--gravity must not be 0,0,0 with a --tool-mass");
  m.torque_scale = torque_scale(o.torque_unit, o.length_unit, "--torque-unit", "--length-unit");
  if (!o.bias.empty()) m.bias = parse_vector<6>(o.bias, "--bias");
  validate(m);
  return m;
}

void classify_sensor_csv(const SensorCsvOptions& o, const Region& region, double r, double tolerance,
                         const std::string& out_path) {
  SensorModel model = resolve_sensor_model(o);
  const bool from_stdin = o.file == "-";
  const std::string name = from_stdin ? "standard input" : echo(o.file);
  const int fd = from_stdin ? STDIN_FILENO : ::open(o.file.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw InputError(fmt::format("cannot read {}: {}", name, std::strerror(errno)));
  struct FdCloser {
    int fd;
    bool own;
    ~FdCloser() {
      if (own) ::close(fd);
    }
  } closer{fd, !from_stdin};
  struct stat st {};
  if (::fstat(fd, &st) == 0 && S_ISDIR(st.st_mode))
    throw InputError(fmt::format("cannot read {}: it is a directory", name));

  // Streamed (dualpeg/io/wrench_csv.hpp's LineReader: one line at a time, lines
  // capped) into an OutputFile (support/output.hpp: a file appears at commit).
  // The output is opened once the input's header has been read, so a log
  // that is refused at its header leaves stdout empty.
  std::optional<OutputFile> out;
  LineReader lines(fd, name, [&out] {
    if (out) out->flush();
  });
  std::optional<Columns> columns;
  std::optional<SensorTransform> to_o;
  if (o.bias_samples == 0) to_o.emplace(model);
  BiasEstimator bias;
  long line = 0, rows = 0, invalid = 0, reported = 0, placed = 0;
  std::array<long, 4> by_status{};
  Eigen::Vector3d max_dropped = Eigen::Vector3d::Zero();
  const auto report = [&](const std::string& why) {
    if (++reported <= 20) std::cerr << fmt::format("dualpeg: {}:{}: {}\n", name, line, why);
  };
  std::string_view raw;
  while (lines.next(raw)) {
    ++line;
    if (line == 1 && raw.substr(0, 3) == "\xEF\xBB\xBF") raw.remove_prefix(3);  // UTF-8 byte-order mark
    while (!raw.empty() && (raw.back() == '\r' || raw.back() == ' ' || raw.back() == '\t')) raw.remove_suffix(1);
    if (raw.find_first_not_of(" \t") == std::string_view::npos) continue;
    const auto fields = split_fields(raw);
    if (!columns) {
      if (!fields) throw InputError(fmt::format("{}:{}: unterminated quote in the header", name, line));
      columns = find_columns(*fields, o, name, line);
      out.emplace(out_path);
      out->write("line,time,fx,fz,m,fy,mx,mz,x,y,status,margin\n");
      continue;
    }
    ++rows;
    std::string time;
    SensorSample s;
    std::string error;
    if (!fields) {
      error = "unterminated quote";
    } else if (fields->size() < columns->needed) {
      error = fmt::format("{} fields, the header has at least {}", fields->size(), columns->needed);
    } else {
      if (columns->time) {
        const auto t = parse_double((*fields)[*columns->time]);
        if (t) time = fmt::format("{}", *t);  // only a number is echoed into the output
      }
      for (std::size_t i = 0; i < 6 && error.empty(); ++i) {
        const auto v = parse_double((*fields)[columns->sample[i]]);
        if (!v || !std::isfinite(*v))
          error = fmt::format("{} '{}' is not a finite number", kComponents[i], echo((*fields)[columns->sample[i]]));
        else
          s(static_cast<Eigen::Index>(i)) = *v;
      }
    }
    if (!error.empty()) {
      report(error);
      ++invalid;
      out->write(fmt::format("{},{},,,,,,,,,invalid,\n", line, time));
      continue;
    }
    if (!to_o) {  // still collecting the bias
      bias.add(s);
      out->write(fmt::format("{},{},,,,,,,,,bias,\n", line, time));
      if (bias.count() == o.bias_samples) {
        model.bias = bias.mean();
        to_o.emplace(model);
      }
      continue;
    }
    const PlanarWrench p = (*to_o)(s);
    const Verdict v = classify(region, r, p.wrench, tolerance);
    ++by_status[static_cast<std::size_t>(v.status)];
    max_dropped = max_dropped.cwiseMax(p.dropped.cwiseAbs());
    const auto& w = p.wrench;
    const bool in_plane = v.status != Status::NoInsertionForce;
    placed += in_plane;
    out->write(fmt::format("{},{},{},{},{},{},{},{},{},{},{},{}\n", line, time, g10(w(0)), g10(w(1)),
                          g10(w(2)), g10(p.dropped(0)), g10(p.dropped(1)), g10(p.dropped(2)),
                          in_plane ? g10(v.x) : "", in_plane ? g10(v.y) : "", status_name(v.status),
                          v.margin ? g10(*v.margin) : ""));
  }
  if (!columns) throw InputError(fmt::format("{}: no header row (expected time,Fx,Fy,Fz,Tx,Ty,Tz)", name));
  if (!to_o)
    throw InputError(fmt::format("{}: --bias-samples {} but only {} readable rows", name,
                                 o.bias_samples, bias.count()));
  const long classified = rows - invalid - bias.count();
  if (classified > 0 && placed == 0)
    throw InputError(fmt::format(
        "{}: no row has Fz > 0 at O (all {} push the pegs out of the holes): the sensor frame or "
        "convention is probably given wrongly — check --sensor-z (the axis pointing down the pegs) "
        "and --sensor-reports (on-tool/by-tool)",
        name, classified));
  out->commit();
  if (reported > 20) std::cerr << fmt::format("dualpeg: ({} further messages not shown)\n", reported - 20);
  std::cerr << fmt::format(
      "dualpeg: {}: {} rows: {} slide, {} jam, {} boundary, {} no-insertion-force, {} bias, {} invalid; "
      "dropped out-of-plane parts at most |Fy| = {:.4g} N, |Mx| = {:.4g}, |Mz| = {:.4g} N*{}\n",
      name, rows, by_status[0], by_status[1], by_status[2], by_status[3], bias.count(), invalid,
      max_dropped(0), max_dropped(1), max_dropped(2), o.length_unit);
}

}  // namespace dualpeg::cli
