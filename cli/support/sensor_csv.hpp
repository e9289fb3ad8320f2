// dualpeg CLI — `dualpeg classify --sensor FILE.csv`: a 6-axis F/T log,
// streamed row by row (constant memory), each sample moved to the diagram's
// wrench at O (dualpeg/sensor.hpp) and classified.
//
// Input (a file, or "-" for stdin; lines read by wrench_csv.hpp's LineReader,
// fields split by its split_fields: quotes, CRLF, a byte-order mark): a header
// row naming the columns (default time,Fx,Fy,Fz,Tx,Ty,Tz; matched without
// regard to case, in any order, other columns ignored; the time column is
// optional), then one sample per row. Forces in N, torques in --torque-unit.
// Blank lines are skipped; a row that does not parse is reported on stderr
// with its line number (the first 20) and written back as "invalid". With
// --bias-samples N the first N readable rows are the bias (status "bias").
//
// Output (CSV, to --out or stdout, through output.hpp's OutputFile: a file
// appears whole at the end or not at all; stdout streams):
//   line,time,fx,fz,m,fy,mx,mz,x,y,status,margin
// fx, fz, m: the wrench at O (N, N·length unit); fy, mx, mz: the out-of-plane
// parts dropped by the planar model. A summary goes to stderr. When no row has
// Fz > 0 at O the frame or the convention is almost surely given wrongly: that
// is an input error (exit 2) and an --out file is not written.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "dualpeg/diagram.hpp"
#include "dualpeg/sensor.hpp"

namespace dualpeg::cli {

struct SensorCsvOptions {
  std::string file;  // --sensor
  std::string columns = "Fx,Fy,Fz,Tx,Ty,Tz";
  std::string time_column;  // --sensor-time-column: must be in the header; unset: "time" if there
  std::string x_axis = "+x", z_axis = "+z";
  std::string rotation_deg = "0";
  std::string offset, origin;  // --sensor-offset D | --sensor-origin X,Y,Z
  std::string reports = "on-tool";
  std::string mass = "0", center_of_mass = "0,0,0", gravity = "0,0,1";
  std::string torque_unit = "N*m", length_unit = "mm";
  std::string bias;  // six numbers
  long bias_samples = 0;
};

// Adds --sensor and its options to `classify`; returns the --sensor option.
CLI::Option* add_sensor_options(CLI::App& cmd, SensorCsvOptions& o);

// The sensor model from the options (the bias as given, or zero); throws
// InputError naming the option.
SensorModel resolve_sensor_model(const SensorCsvOptions& o);

// Streams o.file through the transform and classify(region, r, ·, tolerance),
// writing the CSV above to `out` ("-" = stdout) only when the whole file was
// read. Throws InputError for an unreadable file, a header without a column,
// too few rows for the bias, or no row with Fz > 0.
void classify_sensor_csv(const SensorCsvOptions& o, const Region& region, double r, double tolerance,
                         const std::string& out);

}  // namespace dualpeg::cli
