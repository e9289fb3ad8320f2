// The sensor transform (lib/include/dualpeg/sensor.hpp) against wrenches built
// by hand in a known sensor pose: the test writes the sensor's axes in the
// pegs' frame from the description of the mounting, and the INVERSE transform
// (what the sensor reads for a given wrench at O), then checks that the lib
// gives the wrench back. Also bias, gravity, the by-tool convention, invalid
// models, and `dualpeg classify --sensor` end to end.
#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "../cli/run.hpp"
#include "dualpeg/diagram.hpp"
#include "dualpeg/errors.hpp"
#include "dualpeg/sensor.hpp"

using namespace dualpeg;
using Eigen::Vector3d;

namespace {

constexpr double kPi = 3.14159265358979323846;

// What a sensor with axes R (columns: sensor x, y, z in the pegs' frame P) at
// p_OS reads, in N and N·m (lengths in mm), when the tool receives the force F
// through S with torque T_O about O — the inverse of the lib's transform:
// torque about S = T_O − p_OS × F, then both written in the sensor's axes.
SensorSample reading(const Eigen::Matrix3d& R, const Vector3d& p_os, const Vector3d& F,
                     const Vector3d& T_O) {
  const Vector3d t_s = T_O - p_os.cross(F);
  SensorSample s;
  s << R.transpose() * F, R.transpose() * t_s / 1000.0;  // N·mm → N·m
  return s;
}

void require_near(const Vector3d& a, const Vector3d& b, double tol = 1e-9) {
  INFO("got " << a.transpose() << ", expected " << b.transpose());
  REQUIRE((a - b).norm() <= tol * (1 + b.norm()));
}

}  // namespace

TEST_CASE("identity mounting at O: the sample's Fx, Fz, Ty are the diagram's wrench") {
  SensorModel m;  // +x, +z, no rotation, origin at O, N·mm
  const SensorTransform t(m);
  SensorSample s;
  s << 1, 2, 3, 4, 5, 6;
  const PlanarWrench p = t(s);
  require_near(p.wrench, {1, 3, 5});
  require_near(p.dropped, {2, 4, 6});
}

TEST_CASE("a push to the right above the tips turns the pegs clockwise: M < 0") {
  // Sensor on the axis 100 mm above the tips' midpoint, axes as the pegs'.
  // Fx = 10 N through the sensor origin at height 100 mm: about O the moment
  // is p_z·F_x − p_x·F_z = (−100)(10) = −1000 N·mm (clockwise as drawn with x
  // right and z down; CCW is positive).
  SensorModel m;
  m.pose.origin = {0, 0, -100};
  const PlanarWrench p = SensorTransform(m)((SensorSample() << 10, 0, 0, 0, 0, 0).finished());
  require_near(p.wrench, {10, 0, -1000});
}

TEST_CASE("a sensor mounted with z up reports Ty = -M") {
  // z_S = −z_P, x_S = x_P, so y_S = z_S × x_S = −y_P: a CCW moment M about +y_P
  // is −M about the sensor's y.
  SensorModel m;
  m.pose.z_axis = SensorAxis::MinusZ;
  const PlanarWrench p = SensorTransform(m)((SensorSample() << 0, 0, -7, 0, 3, 0).finished());
  require_near(p.wrench, {0, 7, -3});
}

TEST_CASE("hand-built wrenches in a rotated, offset, remapped sensor pose come back") {
  // The sensor's +y points along the diagram's x turned 30° about the pegs'
  // axis, its z points UP the pegs (−z_P), its origin is at (2, −1, −120) mm;
  // the log is in N·m. Its axes in P, from that description:
  //   y_S = (cos 30°, sin 30°, 0), z_S = (0, 0, −1), x_S = y_S × z_S = (−sin 30°, cos 30°, 0)·(−1)·(−1)
  // i.e. x_S = (−sin 30°, cos 30°, 0)  (check: x_S × y_S = (0, 0, −sin² − cos²) = z_S).
  const double c = std::cos(kPi / 6), s = std::sin(kPi / 6);
  Eigen::Matrix3d R;
  R.col(0) << -s, c, 0;
  R.col(1) << c, s, 0;
  R.col(2) << 0, 0, -1;
  SensorModel m;
  m.pose.x_axis = SensorAxis::PlusY;
  m.pose.z_axis = SensorAxis::MinusZ;
  m.pose.rotation = kPi / 6;
  m.pose.origin = {2, -1, -120};
  m.torque_scale = torque_scale("N*m", "mm");
  REQUIRE(m.torque_scale == 1000);
  const SensorTransform t(m);
  REQUIRE((t.rotation() - R).norm() < 1e-15);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-50, 50);
  for (int i = 0; i < 1000; ++i) {
    const Vector3d F(u(rng), u(rng), u(rng)), T(100 * u(rng), 100 * u(rng), 100 * u(rng));
    const PlanarWrench p = t(reading(R, m.pose.origin, F, T));
    require_near(p.wrench, {F.x(), F.z(), T.y()});
    require_near(p.dropped, {F.y(), T.x(), T.z()});
  }
}

TEST_CASE("by-tool: the sensor reports the negative of the wrench on the tool") {
  SensorModel on, by;
  on.pose.origin = by.pose.origin = {0, 0, -80};
  by.convention = ForceConvention::ByTool;
  SensorSample s;
  s << 1, -2, 30, 0.4, -0.5, 0.6;
  require_near(SensorTransform(by)(-s).wrench, SensorTransform(on)(s).wrench, 1e-15);
}

TEST_CASE("bias: the mean of the first samples is removed") {
  SensorSample offset;
  offset << 0.3, -0.2, 1.5, 0.01, -0.02, 0.005;
  BiasEstimator b;
  REQUIRE_THROWS_AS(b.mean(), InputError);
  // samples around the offset (symmetric noise, so the mean is the offset)
  for (double e : {-0.1, 0.1, -0.05, 0.05}) b.add(offset + SensorSample::Constant(e));
  REQUIRE((b.mean() - offset).norm() < 1e-15);
  SensorModel m;
  m.bias = b.mean();
  SensorSample loaded;
  loaded << 2, 0, 20, 0, 0.7, 0;
  require_near(SensorTransform(m)(loaded + offset).wrench, {2, 20, 0.7}, 1e-14);
}

TEST_CASE("gravity: a free-hanging tilted tool gives no wrench once compensated") {
  // Tool of 1.5 kg, centre of mass at (4, 0, −60) mm, gravity tilted 10° toward
  // +x in the pegs' frame; sensor at (0, 0, −110), unloaded zero as the bias.
  // Hanging free, the sensor carries the weight: the force on the tool through
  // S is −m·g·ĝ, with torque about S (p_C − p_S) × (m·g·ĝ)·(−1)... written
  // directly: the weight W = m·g·ĝ acts at C; the sensor balances it, F = −W
  // through S, T_S = −(p_C − p_S) × W.
  const double g = 9.80665, mass = 1.5, a = 10 * kPi / 180;
  const Vector3d dir(std::sin(a), 0, std::cos(a)), p_c(4, 0, -60), p_s(0, 0, -110);
  const Vector3d W = mass * g * dir;
  SensorModel m;
  m.pose.origin = p_s;
  m.torque_scale = 1000;  // N·m log, mm lengths
  m.gravity.mass = mass;
  m.gravity.center_of_mass = p_c;
  m.gravity.direction = 3 * dir;  // not normalised on purpose: only the direction counts
  const SensorTransform t(m);
  const Vector3d F_s = -W, T_S = -(p_c - p_s).cross(W);
  SensorSample s;
  s << F_s, T_S / 1000;
  require_near(t(s).wrench, {0, 0, 0}, 1e-12);
  require_near(t(s).dropped, {0, 0, 0}, 1e-12);

  SECTION("pushed into the holes: the applied wrench is the sensor's plus the weight") {
    // A contact load adds the wrench (Fx, Fz, M) = (3, 40, −250) at O on top of
    // holding the weight: the sensor reads the free-hanging values plus it.
    const Vector3d F(3, 0, 40), T_O(0, -250, 0);
    SensorSample extra;
    extra << F, (T_O - p_s.cross(F)) / 1000;
    require_near(t(s + extra).wrench, {3, 40, -250}, 1e-12);
  }
}

TEST_CASE("invalid sensor models are refused with the field named") {
  SensorModel m;
  m.pose.x_axis = SensorAxis::MinusZ;  // same axis as z (sign aside)
  REQUIRE_THROWS_WITH(SensorTransform(m), Catch::Contains("different sensor axes"));
  m = {};
  m.gravity.mass = -1;
  REQUIRE_THROWS_WITH(validate(m), Catch::Contains("tool mass"));
  m = {};
  m.gravity.mass = 1;
  m.gravity.direction = Vector3d::Zero();
  REQUIRE_THROWS_WITH(validate(m), Catch::Contains("gravity direction"));
  m = {};
  m.torque_scale = 0;
  REQUIRE_THROWS_WITH(validate(m), Catch::Contains("torque scale"));
  REQUIRE_THROWS_WITH(parse_sensor_axis("w", "--sensor-x"), Catch::Contains("--sensor-x"));
  REQUIRE(parse_sensor_axis("Y", "x") == SensorAxis::PlusY);
  REQUIRE_THROWS_WITH(torque_scale("kN*m", "mm"), Catch::Contains("torque unit"));
  REQUIRE_THROWS_AS(SensorTransform({})((SensorSample() << 1, 2, NAN, 0, 0, 0).finished()), InputError);
}

// ---- dualpeg classify --sensor, end to end -------------------------------

namespace {

// A log written by the test: the sensor is 120 mm above the tips, mounted with
// its z axis UP the pegs and its x axis along the diagram's −x (so y_S = z_S ×
// x_S = (−z) × (−x) = z × x = +y_P), reporting N·m, with a bias of the first 3 rows.
struct Log {
  std::filesystem::path path;
  std::vector<Vector3d> wrench;  // the wrenches at O that were logged
};

Log write_log(const std::string& name, bool flip_fz_axis) {
  Eigen::Matrix3d R;
  R.col(0) << -1, 0, 0;
  R.col(1) << 0, 1, 0;
  R.col(2) << 0, 0, -1;
  if (flip_fz_axis) R.col(2) *= -1, R.col(1) *= -1;  // the log a differently mounted sensor writes
  const Vector3d p_os(0, 0, -120);
  SensorSample bias;
  bias << 0.5, -0.3, 2.0, 0.01, 0.02, -0.01;
  Log log{cli_test::scratch_dir() / name, {}};
  std::ofstream out(log.path);
  out << "time,Fx,Fy,Fz,Tx,Ty,Tz,temperature\n";
  for (int i = 0; i < 3; ++i) out << i * 0.001 << "," << bias(0) << "," << bias(1) << "," << bias(2) << ","
                                  << bias(3) << "," << bias(4) << "," << bias(5) << ",25\n";
  for (int i = 0; i < 20; ++i) {
    const Vector3d F(0.5 * (i - 10), 0.1, 10 + i), T_O(0.2, 30.0 * (i - 8), -0.1);
    const SensorSample s = reading(R, p_os, F, T_O) + bias;
    out.precision(17);
    out << (i + 3) * 0.001;
    for (int c = 0; c < 6; ++c) out << "," << s(c);
    out << ",25\n";
    log.wrench.push_back({F.x(), F.z(), T_O.y()});
  }
  return log;
}

const std::string kPose = "--sensor-x -x --sensor-z -z --sensor-offset 120 --bias-samples 3";

// The comma-separated fields of a verdict file's line.
std::vector<std::string> csv_fields(const std::string& line) {
  std::vector<std::string> f;
  std::stringstream ss(line);
  for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
  return f;
}

}  // namespace

TEST_CASE("classify --sensor: each logged wrench is recovered at O and classified") {
  const Log log = write_log("sensor.csv", false);
  const auto out = cli_test::scratch_dir() / "verdicts.csv";
  const auto r = cli_test::run("classify --mode two-point-inner --sensor " + log.path.string() + " " +
                               kPose + " --out " + out.string());
  INFO(r.err);
  REQUIRE(r.status == 0);
  REQUIRE_THAT(r.err, Catch::Contains("23 rows") && Catch::Contains("3 bias"));
  std::ifstream in(out);
  std::string line;
  std::getline(in, line);
  REQUIRE(line == "line,time,fx,fz,m,fy,mx,mz,x,y,status,margin");
  const Geometry g = default_geometry(Mode::TwoPointInner);
  const Region region = jamming_region(Mode::TwoPointInner, g);
  int rows = 0, bias_rows = 0;
  while (std::getline(in, line)) {
    const std::vector<std::string> f = csv_fields(line);
    if (f.size() > 10 && f[10] == "bias") {
      ++bias_rows;
      continue;
    }
    REQUIRE(f.size() >= 11);
    const Vector3d& w = log.wrench[static_cast<std::size_t>(rows++)];
    require_near({std::stod(f[2]), std::stod(f[3]), std::stod(f[4])}, w, 1e-8);
    require_near({std::stod(f[5]), std::stod(f[6]), std::stod(f[7])}, {0.1, 0.2, -0.1}, 1e-6);
    REQUIRE(f[10] == status_name(classify(region, g.r(), w).status));
  }
  REQUIRE(rows == 20);
  REQUIRE(bias_rows == 3);
}

// The same log against a row's region (--parts, any number of pegs): each
// logged wrench comes back at O, and its verdict and margin are those of the
// same wrench given as a CSV row (the --csv path, which has no sensor model).
TEST_CASE("classify --parts --sensor: the log's wrenches are recovered and classified as --csv classifies them") {
  const Log log = write_log("parts-sensor.csv", false);
  const auto dir = cli_test::scratch_dir();
  const std::string parts = std::string(DUALPEG_SOURCE_DIR) + "/geometries/parts/three-pins.toml";
  const auto from_sensor = dir / "parts-sensor-verdicts.csv", wrenches = dir / "parts-wrenches.csv",
             from_csv = dir / "parts-csv-verdicts.csv";
  {
    std::ofstream w(wrenches);
    w.precision(17);
    w << "fx,fz,m\n";
    for (const Vector3d& x : log.wrench) w << x[0] << "," << x[1] << "," << x[2] << "\n";
  }
  const std::string basis = "classify --parts " + parts + " --depth 5 ";
  const auto a = cli_test::run(basis + "--sensor " + log.path.string() + " " + kPose + " --out " + from_sensor.string());
  INFO(a.err);
  REQUIRE(a.status == 0);
  const auto b = cli_test::run(basis + "--csv " + wrenches.string() + " --out " + from_csv.string());
  INFO(b.err);
  REQUIRE(b.status == 0);
  const auto rows = [](const std::filesystem::path& path) {
    std::ifstream in(path);
    std::vector<std::vector<std::string>> out;
    std::string line;
    std::getline(in, line);  // the header
    while (std::getline(in, line)) out.push_back(csv_fields(line));
    return out;
  };
  std::vector<std::vector<std::string>> sensed;
  for (auto& f : rows(from_sensor))
    if (!(f.size() > 10 && f[10] == "bias")) sensed.push_back(f);
  const auto given = rows(from_csv);
  REQUIRE(sensed.size() == log.wrench.size());
  REQUIRE(given.size() == log.wrench.size());
  std::map<std::string, int> verdicts;
  for (std::size_t i = 0; i < sensed.size(); ++i) {
    INFO("row " << i);
    const auto& f = sensed[i];
    const auto& g = given[i];
    REQUIRE(f.size() >= 12);
    require_near({std::stod(f[2]), std::stod(f[3]), std::stod(f[4])}, log.wrench[i], 1e-8);
    // the CSV verdict file's columns: fx, fz, m, x, y, status, margin
    REQUIRE(g.size() >= 7);
    CHECK(std::stod(f[8]) == Approx(std::stod(g[3])).margin(1e-9));
    CHECK(std::stod(f[9]) == Approx(std::stod(g[4])).margin(1e-9));
    CHECK(f[10] == g[5]);
    CHECK(std::stod(f[11]) == Approx(std::stod(g[6])).margin(1e-8));
    ++verdicts[f[10]];
  }
  CHECK(verdicts["slide"] > 0);  // the log reaches both sides of the row's region
  CHECK(verdicts["jam"] > 0);
}

TEST_CASE("classify --sensor: a frame given wrongly is caught when no row pushes in") {
  // The log's sensor has z DOWN the pegs, but the user says -z: every Fz at O
  // comes out negative.
  const Log log = write_log("flipped.csv", true);
  const auto out = cli_test::scratch_dir() / "never.csv";
  std::filesystem::remove(out);
  const auto r = cli_test::run("classify --mode two-point-inner --sensor " + log.path.string() + " " +
                               kPose + " --out " + out.string());
  REQUIRE(r.status == 2);
  REQUIRE_THAT(r.err, Catch::Contains("no row has Fz > 0") && Catch::Contains("--sensor-z"));
  REQUIRE(!std::filesystem::exists(out));
  REQUIRE(r.out.empty());
}

TEST_CASE("classify --sensor: bad options and files name the problem") {
  const Log log = write_log("ok.csv", false);
  const std::string base = "classify --mode two-point-inner --sensor " + log.path.string() + " ";
  const auto target = cli_test::scratch_dir() / "refused.csv";
  const auto check = [&](const std::string& opts, const std::string& message) {
    std::filesystem::remove(target);
    const auto r = cli_test::run(base + opts + " --out " + target.string());
    INFO(opts << " → " << r.err);
    REQUIRE(r.status == 2);
    REQUIRE_THAT(r.err, Catch::Contains(message));
    REQUIRE(r.out.empty());
    REQUIRE(!std::filesystem::exists(target));  // no partial output file
  };
  check("--sensor-x +z", "different sensor axes");
  check("--sensor-x up", "--sensor-x");
  check("--torque-unit kNm", "--torque-unit");
  check("--sensor-columns a,b,c", "six columns");
  check("--sensor-columns Fx,Fy,Fz,Tx,Ty,Mz", "header has no column 'Mz'");
  check("--bias-samples 100", "only 23 readable rows");
  check("--bias 1,2,3", "--bias must be FX,FY,FZ,TX,TY,TZ (6 numbers");
  check("--tool-mass -2", "--tool-mass");
  check("--sensor-offset 10 --sensor-origin 0,0,-10", "excludes");
  // A named time column must be there (a misspelling used to be ignored), and
  // may not be empty.
  check("--sensor-time-column tiem", "header has no column 'tiem' (--sensor-time-column names it)");
  check("--sensor-time-column ''", "--sensor-time-column: the value is empty");
  // The weight's scale rule, named by the flag: 1e308 kg * 9.8 m/s^2 overflows a
  // double (it used to end as "wrench (-nan, inf, -nan) must be finite").
  check("--tool-mass 1e308", "--tool-mass 1e308 (with --tool-com): its weight m*g = inf N");
  // A finite weight whose moment overflows: 1e300 kg at 1e10 mm from O.
  check("--tool-mass 1e300 --tool-com 1e10,0,0", "the weight's moment about O, |centre of mass|*m*g = inf");
}

TEST_CASE("classify --sensor: a header that names a column twice is refused, naming it") {
  // Case is ignored in the header, so "fz" and "Fz" are the same column; so are
  // two "time" columns (the copied one would be a guess).
  const auto log = cli_test::scratch_dir() / "twice.csv";
  for (const std::string header : {"time,Fx,Fy,Fz,Tx,Ty,Tz,fz", "time,Fx,Fy,Fz,Tx,Ty,Tz,TIME"}) {
    {
      std::ofstream out(log);
      out << header << "\n0,0,0,10,0,0,0,1\n";
    }
    const auto target = cli_test::scratch_dir() / "twice-out.csv";
    std::filesystem::remove(target);
    const auto r =
        cli_test::run("classify --mode two-point-inner --sensor " + log.string() + " --out " + target.string());
    INFO(header << " -> " << r.err);
    REQUIRE(r.status == 2);
    const std::string twice = header.ends_with("fz") ? "header names column 'Fz' twice (fields 4 and 8)"
                                                     : "header names column 'time' twice (fields 1 and 8)";
    REQUIRE_THAT(r.err, Catch::Contains(twice));
    REQUIRE(!std::filesystem::exists(target));
  }
}

TEST_CASE("sensor model: the tool's weight must stay within a double (the library's own rule)") {
  ToolGravity g;
  g.mass = 2;
  CHECK(tool_weight_problem(g).empty());
  g.mass = 1e308;  // 1e308 * 9.80665 > DBL_MAX = 1.797e308
  CHECK_THAT(tool_weight_problem(g), Catch::Contains("m*g = inf"));
  SensorModel m;
  m.gravity = g;
  CHECK_THROWS_WITH(validate(m), Catch::Contains("tool mass 1e+308: its weight"));
}
