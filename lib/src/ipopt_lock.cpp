#include "ipopt_lock.hpp"

namespace dualpeg {

std::unique_lock<std::recursive_mutex> lock_ipopt() {
  static std::recursive_mutex m;  // one per process: MUMPS's state is (ipopt_lock.hpp)
  return std::unique_lock(m);
}

}  // namespace dualpeg
