// A downstream program: classifies wrenches against the default two-point inner
// diagram using only dualpeg::model. Prints one status per wrench.
#include <dualpeg/diagram.hpp>
#include <iostream>

int main() {
  const dualpeg::Mode mode = dualpeg::Mode::TwoPointInner;
  const dualpeg::Geometry g = dualpeg::default_geometry(mode);
  const dualpeg::Region region = dualpeg::jamming_region(mode, g);
  for (const Eigen::Vector3d w : {Eigen::Vector3d(0, 10, 0), Eigen::Vector3d(0, 10, 1e4)})
    std::cout << dualpeg::status_name(dualpeg::classify(region, g.r(), w).status) << "\n";
}
