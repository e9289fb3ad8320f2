// dualpeg — the diagram's wrench (Fx, Fz, M) at O from a 6-axis force/torque
// sensor sample.
//
// A wrist F/T sensor sits between the robot's flange and the tool that holds
// the pegs. It reports six numbers in its own right-handed frame S:
// (Fx, Fy, Fz, Tx, Ty, Tz), the torques about S's origin. The jamming diagram
// wants the planar wrench applied to the pegs at O, the midpoint between the
// peg tips, in the pegs' frame P (docs/design.md): x right, z down (insertion), and
// y = z × x, which points OUT of the drawing. A moment about +y by the right-
// hand rule therefore turns counter-clockwise as drawn with x right and z down:
// the project's M is exactly the y component of the torque about O,
//     M = τ_y = p_z·F_x − p_x·F_z        (τ = p × F),
// and a right-handed sensor whose z axis points down the pegs (insertion) and
// whose x axis is the diagram's x reports Ty = M at its own origin. Mount it
// with z pointing up instead (x kept) and its y points into the drawing:
// M = −Ty. SensorPose below states any mounting this way.
//
// The transform of one sample s (SensorTransform::operator()):
//   1. s ← s − bias                    (sensor frame, the sample's units)
//   2. F_S = s[0:3], T_S = torque_scale · s[3:6]     (torques → N·length unit)
//   3. by-tool convention: F_S, T_S ← −F_S, −T_S      (we want the wrench ON the tool)
//   4. F = R·F_S,  T = R·T_S + p_OS × F               (R = R_PS; moved from S to O)
//   5. gravity: F += m·g·ĝ,  T += p_OC × (m·g·ĝ)      (the tool's weight is applied too)
//   6. wrench = (F_x, F_z, T_y);  dropped = (F_y, T_x, T_z)
// The dropped, out-of-plane parts are returned so a user sees when the planar
// model does not fit the measurement (a large Fy or Tx means the load is not in
// the pegs' plane).
//
// Gravity and bias. After step 1 with a bias taken while the tool hangs free in
// the same orientation, the tool's weight is already part of the bias
// (reading − bias = on-tool wrench + weight), so leave mass = 0. Give a mass
// (step 5) only when the bias is the unloaded sensor's zero or was taken in
// another orientation; otherwise the weight is counted twice.
//
// Typical use:
//   SensorModel m;
//   m.pose.origin = {0, 0, -120};   // sensor 120 mm above the tips' midpoint
//   m.torque_scale = 1000;          // the sensor reports N·m, the geometry is in mm
//   SensorTransform to_O(m);        // throws InputError for an invalid model
//   PlanarWrench w = to_O(sample);  // w.wrench goes to classify() (diagram.hpp)
#pragma once

#include <Eigen/Core>
#include <string_view>

namespace dualpeg {

// One sample as the sensor reports it: (Fx, Fy, Fz, Tx, Ty, Tz) in frame S.
using SensorSample = Eigen::Matrix<double, 6, 1>;

// A sensor axis with its sign.
enum class SensorAxis { PlusX, MinusX, PlusY, MinusY, PlusZ, MinusZ };
// "+x", "-x", "x" (= "+x"), … "-z"; throws InputError naming `what`.
SensorAxis parse_sensor_axis(std::string_view text, std::string_view what);
std::string_view sensor_axis_name(SensorAxis a);  // "+x", "-x", …

// Which wrench the sensor reports: the one the robot side applies ON the tool
// (most vendors' convention for a tool mounted on the sensor's tool side), or
// the one the tool exerts BY itself on the sensor (its negative).
enum class ForceConvention { OnTool, ByTool };
// "on-tool", "by-tool"; InputError names `what` (the front end's field).
ForceConvention parse_force_convention(std::string_view text,
                                       std::string_view what = "sensor convention");

// Where the sensor frame S sits in the pegs' frame P.
struct SensorPose {
  // The sensor axes along the diagram's +x and along the pegs' axis +z (down,
  // the insertion direction) before `rotation`. They must be different axes;
  // the third follows from right-handedness (y = z × x).
  SensorAxis x_axis = SensorAxis::PlusX;
  SensorAxis z_axis = SensorAxis::PlusZ;
  // Rotation of the sensor about the pegs' axis, radians: the sensor axis named
  // by x_axis points along cos φ·x̂ + sin φ·ŷ of P (right-hand rule about +z,
  // which looks clockwise from above, looking down the insertion direction).
  double rotation = 0;
  // p_OS: the sensor's origin from O in P, length unit of the geometry. A
  // sensor on the pegs' axis a distance D above the tips is (0, 0, −D).
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
};

// The tool's weight (everything on the tool side of the sensor).
struct ToolGravity {
  double mass = 0;                                     // kg; 0 = no compensation
  Eigen::Vector3d center_of_mass = Eigen::Vector3d::Zero();  // p_OC in P, length unit
  Eigen::Vector3d direction{0, 0, 1};                  // ĝ in P (normalised); default down the pegs
  double g = 9.80665;                                  // m/s², standard gravity
};

struct SensorModel {
  SensorPose pose;
  ForceConvention convention = ForceConvention::OnTool;
  ToolGravity gravity;
  // Factor from the sample's torque unit to N·(geometry length unit): 1000 for
  // N·m samples with a geometry in mm, 1 for N·mm (or N·m with metres).
  double torque_scale = 1;
  // Subtracted from every sample first (sensor frame, the sample's units).
  SensorSample bias = SensorSample::Zero();
};
// The factor from a torque unit ("N*m" or "N*mm") to N·(length unit: "mm" or
// "m"): torque_scale("N*m", "mm") = 1000. Throws InputError naming the unit
// as torque_what or length_what (the front end's field).
double torque_scale(std::string_view torque_unit, std::string_view length_unit,
                    std::string_view torque_what = "torque unit",
                    std::string_view length_what = "length unit");

// The scale rule for the tool's weight: m·g and its moment about O,
// |centre of mass|·m·g, must be finite doubles (a weight of 1e308 kg · 9.8 m/s²
// overflows to inf and every wrench would be NaN). Empty when the rule holds,
// else the rule broken, as a phrase with the values ("its weight m*g = inf N
// ..."), for a message that names the field in the caller's spelling.
std::string tool_weight_problem(const ToolGravity& g);

// Throws InputError naming the field: non-finite values, x_axis and z_axis on
// the same sensor axis, mass < 0, torque_scale ≤ 0, a zero gravity direction
// with a mass, g ≤ 0, a weight beyond the scale rule above.
void validate(const SensorModel& m);

// R_PS: columns are the sensor's axes x_S, y_S, z_S written in P.
Eigen::Matrix3d sensor_rotation(const SensorPose& pose);

struct PlanarWrench {
  Eigen::Vector3d wrench;   // (Fx, Fz, M) at O in P — what classify() takes
  Eigen::Vector3d dropped;  // (Fy, Mx, Mz) at O in P — the out-of-plane parts
};

// The transform of the file comment, with R_PS and the gravity wrench
// precomputed. No heap allocation; a few dozen flops per sample.
class SensorTransform {
 public:
  explicit SensorTransform(const SensorModel& m);  // validates m
  const SensorModel& model() const { return model_; }
  const Eigen::Matrix3d& rotation() const { return r_ps_; }
  // Throws InputError when a component of the sample is not finite.
  PlanarWrench operator()(const SensorSample& s) const;

 private:
  SensorModel model_;
  Eigen::Matrix3d r_ps_;
  Eigen::Vector3d weight_force_, weight_moment_;  // m·g·ĝ and p_OC × m·g·ĝ at O
};

// The mean of the first samples of a log: the sensor's bias when the tool
// touches nothing (constant memory, streamed).
class BiasEstimator {
 public:
  void add(const SensorSample& s) {
    sum_ += s;
    ++count_;
  }
  long count() const { return count_; }
  // Throws InputError when no sample was added.
  SensorSample mean() const;

 private:
  SensorSample sum_ = SensorSample::Zero();
  long count_ = 0;
};

}  // namespace dualpeg
