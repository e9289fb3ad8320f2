#include "support/sensor_csv.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <iostream>
#include <numbers>
#include <optional>

#include "dualpeg/errors.hpp"
#include "dualpeg/parse.hpp"
#include "support/options.hpp"
#include "support/wrench_csv.hpp"

namespace dualpeg::cli {
namespace {

std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  const auto e = s.find_last_not_of(" \t\r");
  return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}

// "X,Y,Z" (n numbers) for an option; throws InputError naming it.
template <int N>
Eigen::Matrix<double, N, 1> parse_vector(const std::string& text, const std::string& what) {
  const auto parts = split_fields(text);
  if (static_cast<int>(parts.size()) != N)
    throw InputError(fmt::format("{} must be {} comma-separated numbers (got '{}')", what, N, text));
  Eigen::Matrix<double, N, 1> v;
  for (int i = 0; i < N; ++i) v(i) = parse_number(parts[static_cast<std::size_t>(i)], what);
  return v;
}

// The output, staged in a temporary file (constant memory) and moved to its
// place — renamed over a file, or copied to stdout — only on commit().
class StagedOutput {
 public:
  explicit StagedOutput(const std::string& target) : target_(target) {
    if (target_ == "-") {
      file_ = std::tmpfile();
      if (file_ == nullptr) throw InputError("cannot create a temporary file for the output");
    } else {
      const std::filesystem::path t(target_);
      staged_ = (t.parent_path() / ("." + t.filename().string() + ".dualpeg-partial")).string();
      file_ = std::fopen(staged_.c_str(), "wb");
      if (file_ == nullptr) throw InputError(fmt::format("cannot write '{}'", target_));
    }
  }
  StagedOutput(const StagedOutput&) = delete;
  StagedOutput& operator=(const StagedOutput&) = delete;
  ~StagedOutput() {
    if (file_ != nullptr) std::fclose(file_);
    if (!staged_.empty() && !committed_) std::remove(staged_.c_str());
  }
  void write(const std::string& s) {
    if (std::fwrite(s.data(), 1, s.size(), file_) != s.size())
      throw InputError(fmt::format("cannot write '{}'", target_));
  }
  void commit() {
    if (target_ == "-") {
      std::rewind(file_);
      std::array<char, 1 << 16> buf;
      std::size_t n;
      while ((n = std::fread(buf.data(), 1, buf.size(), file_)) > 0) std::cout.write(buf.data(), static_cast<std::streamsize>(n));
      std::cout.flush();
    } else {
      if (std::fclose(std::exchange(file_, nullptr)) != 0 ||
          std::rename(staged_.c_str(), target_.c_str()) != 0)
        throw InputError(fmt::format("cannot write '{}'", target_));
    }
    committed_ = true;
  }

 private:
  std::string target_, staged_;
  std::FILE* file_ = nullptr;
  bool committed_ = false;
};

constexpr std::array<const char*, 6> kComponents = {"Fx", "Fy", "Fz", "Tx", "Ty", "Tz"};

struct Columns {
  std::array<std::size_t, 6> sample;
  std::optional<std::size_t> time;
  std::size_t needed = 0;  // fields a row must have
};

Columns find_columns(const std::vector<std::string>& header, const SensorCsvOptions& o, int line) {
  const auto names = split_fields(o.columns);
  if (names.size() != 6)
    throw InputError(fmt::format("--sensor-columns must name six columns FX,FY,FZ,TX,TY,TZ (got '{}')",
                                 o.columns));
  const auto find = [&](const std::string& name) -> std::optional<std::size_t> {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (lower(header[i]) == lower(name)) return i;
    return std::nullopt;
  };
  Columns c;
  for (std::size_t i = 0; i < 6; ++i) {
    const auto at = find(names[i]);
    if (!at)
      throw InputError(fmt::format("{}:{}: header has no column '{}' ({} of the sensor; "
                                   "--sensor-columns names them)",
                                   o.file, line, names[i], kComponents[i]));
    c.sample[i] = *at;
    c.needed = std::max(c.needed, *at + 1);
  }
  if (!o.time_column.empty()) c.time = find(o.time_column);
  if (c.time) c.needed = std::max(c.needed, *c.time + 1);
  return c;
}

std::string g10(double v) { return fmt::format("{:.10g}", v); }

}  // namespace

CLI::Option* add_sensor_options(CLI::App& cmd, SensorCsvOptions& o) {
  auto* sensor = cmd.add_option("--sensor", o.file,
                                "classify every sample of a 6-axis F/T log (CSV with a header "
                                "time,Fx,Fy,Fz,Tx,Ty,Tz)")
                     ->type_name("FILE");
  const auto add = [&](const char* name, std::string& target, const char* help, const char* type) {
    cmd.add_option(name, target, help)->type_name(type)->needs(sensor);
  };
  add("--sensor-columns", o.columns, "the six column names (default Fx,Fy,Fz,Tx,Ty,Tz)", "FX,FY,FZ,TX,TY,TZ");
  add("--sensor-time-column", o.time_column, "the time column, copied to the output (default time)", "NAME");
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
  auto* n = cmd.add_option("--bias-samples", o.bias_samples, "the bias is the mean of the first N rows")
                ->type_name("N")
                ->check(CLI::Range(0L, 1000000000L))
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
  if (o.reports != "on-tool" && o.reports != "by-tool")
    throw InputError(fmt::format("--sensor-reports must be on-tool or by-tool (got '{}')", o.reports));
  m.convention = parse_force_convention(o.reports);
  m.gravity.mass = parse_number(o.mass, "--tool-mass");
  if (m.gravity.mass < 0) throw InputError(fmt::format("--tool-mass must be >= 0 (got '{}')", o.mass));
  m.gravity.center_of_mass = parse_vector<3>(o.center_of_mass, "--tool-com");
  m.gravity.direction = parse_vector<3>(o.gravity, "--gravity");
  if (m.gravity.mass > 0 && m.gravity.direction.norm() == 0)
    throw InputError("--gravity must not be 0,0,0 with a --tool-mass");
  if (o.torque_unit != "N*m" && o.torque_unit != "N*mm")
    throw InputError(fmt::format("--torque-unit must be N*m or N*mm (got '{}')", o.torque_unit));
  if (o.length_unit != "mm" && o.length_unit != "m")
    throw InputError(fmt::format("--length-unit must be mm or m (got '{}')", o.length_unit));
  m.torque_scale = torque_scale(o.torque_unit, o.length_unit);
  if (!o.bias.empty()) m.bias = parse_vector<6>(o.bias, "--bias");
  validate(m);
  return m;
}

void classify_sensor_csv(const SensorCsvOptions& o, const Region& region, double r, double tolerance,
                         const std::string& out_path) {
  SensorModel model = resolve_sensor_model(o);
  std::ifstream in(o.file, std::ios::binary);
  if (!in) throw InputError(fmt::format("cannot read '{}'", o.file));
  StagedOutput out(out_path);
  out.write("line,time,fx,fz,m,fy,mx,mz,x,y,status,margin\n");

  std::optional<Columns> columns;
  std::optional<SensorTransform> to_o;
  if (o.bias_samples == 0) to_o.emplace(model);
  BiasEstimator bias;
  long rows = 0, invalid = 0, placed = 0;
  std::array<long, 4> by_status{};
  Eigen::Vector3d max_dropped = Eigen::Vector3d::Zero();
  std::string raw;
  int line = 0;
  while (std::getline(in, raw)) {
    ++line;
    const std::string row = trim(raw);
    if (row.empty()) continue;
    const auto fields = split_fields(row);
    if (!columns) {
      columns = find_columns(fields, o, line);
      continue;
    }
    ++rows;
    const std::string time = columns->time && *columns->time < fields.size() ? fields[*columns->time] : "";
    SensorSample s;
    std::string error;
    if (fields.size() < columns->needed) {
      error = fmt::format("{} fields, the header has at least {}", fields.size(), columns->needed);
    } else {
      for (std::size_t i = 0; i < 6 && error.empty(); ++i) {
        const auto v = parse_double(fields[columns->sample[i]]);
        if (!v || !std::isfinite(*v))
          error = fmt::format("{} '{}' is not a finite number", kComponents[i], fields[columns->sample[i]]);
        else
          s(static_cast<Eigen::Index>(i)) = *v;
      }
    }
    if (!error.empty()) {
      std::cerr << fmt::format("dualpeg: {}:{}: {}\n", o.file, line, error);
      ++invalid;
      out.write(fmt::format("{},{},,,,,,,,,invalid,\n", line, time));
      continue;
    }
    if (!to_o) {  // still collecting the bias
      bias.add(s);
      out.write(fmt::format("{},{},,,,,,,,,bias,\n", line, time));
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
    out.write(fmt::format("{},{},{},{},{},{},{},{},{},{},{},{}\n", line, time, g10(w(0)), g10(w(1)),
                          g10(w(2)), g10(p.dropped(0)), g10(p.dropped(1)), g10(p.dropped(2)),
                          in_plane ? g10(v.x) : "", in_plane ? g10(v.y) : "", status_name(v.status),
                          v.margin ? g10(*v.margin) : ""));
  }
  if (!columns) throw InputError(fmt::format("{}: no header row (expected time,Fx,Fy,Fz,Tx,Ty,Tz)", o.file));
  if (!to_o)
    throw InputError(fmt::format("{}: --bias-samples {} but only {} readable rows", o.file,
                                 o.bias_samples, bias.count()));
  const long classified = rows - invalid - bias.count();
  if (classified > 0 && placed == 0)
    throw InputError(fmt::format(
        "{}: no row has Fz > 0 at O (all {} push the pegs out of the holes): the sensor frame or "
        "convention is probably given wrongly — check --sensor-z (the axis pointing down the pegs) "
        "and --sensor-reports (on-tool/by-tool)",
        o.file, classified));
  out.commit();
  std::cerr << fmt::format(
      "dualpeg: {}: {} rows: {} slide, {} jam, {} boundary, {} no-insertion-force, {} bias, {} invalid; "
      "dropped out-of-plane parts at most |Fy| = {:.4g} N, |Mx| = {:.4g}, |Mz| = {:.4g} N*{}\n",
      o.file, rows, by_status[0], by_status[1], by_status[2], by_status[3], bias.count(), invalid,
      max_dropped(0), max_dropped(1), max_dropped(2), o.length_unit);
}

}  // namespace dualpeg::cli
