// A downstream program: classifies wrenches against the default two-point inner
// diagram using dualpeg::model, then reads a geometry file's text with
// dualpeg::io and prints its mean peg radius. Prints one line each.
#include <dualpeg/diagram.hpp>
#include <dualpeg/io/geometry_file.hpp>
#include <iostream>

int main() {
  const dualpeg::Mode mode = dualpeg::Mode::TwoPointInner;
  const dualpeg::Geometry g = dualpeg::default_geometry(mode);
  const dualpeg::Region region = dualpeg::jamming_region(mode, g);
  for (const Eigen::Vector3d w : {Eigen::Vector3d(0, 10, 0), Eigen::Vector3d(0, 10, 1e4)})
    std::cout << dualpeg::status_name(dualpeg::classify(region, g.r(), w).status) << "\n";
  const dualpeg::Geometry file =
      dualpeg::io::parse_geometry_toml("mu = 0.2\nl = 5\nr1 = 5\nr2 = 4\nsp = 30\nsh = 30\n", "g.toml");
  std::cout << "r " << file.r() << "\n";
}
