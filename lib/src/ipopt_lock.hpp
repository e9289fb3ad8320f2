// dualpeg — the one lock around every Ipopt call (issue 22, "Threads").
//
// Ipopt's linear solver as packaged (Debian's sequential MUMPS 5.5) keeps
// Fortran module state (dmumps_load, the front data manager) that each
// factorisation sets up and frees: two solves at once in one process crash
// (SIGSEGV in DMUMPS_LOAD_INIT, dmumps_upper_predict). So every call into an
// IpoptApplication that can reach MUMPS (OptimizeTNLP, ReOptimizeTNLP) and
// its release (MUMPS's JOB_END) hold one process-wide lock; the rest of a run
// (NLopt, the active-set step solver, Newton, the geometry) runs unlocked, so
// threads still overlap there. The lock is recursive: design's Ipopt solve
// calls insert(), whose stage may be Ipopt, on the same thread.
//
// Use: hold the application as a LockedIpopt instead of a SmartPtr; every
// `app->...` call then runs under the lock (the proxy returned by -> holds it
// to the end of the full expression):
//   LockedIpopt app = IpoptApplicationFactory();
//   app->Options()->SetIntegerValue("print_level", 0);
//   const auto status = app->OptimizeTNLP(nlp);
#pragma once

#include <coin/IpIpoptApplication.hpp>
#include <mutex>

namespace dualpeg {

// The lock itself (for a call not made through LockedIpopt).
std::unique_lock<std::recursive_mutex> lock_ipopt();

class LockedIpopt {
 public:
  LockedIpopt() = default;
  // From IpoptApplicationFactory(), as the SmartPtr it replaces (not explicit).
  LockedIpopt(Ipopt::IpoptApplication* app) : app_(app) {}  // NOLINT(google-explicit-constructor)
  LockedIpopt& operator=(Ipopt::IpoptApplication* app) {
    const auto lock = lock_ipopt();  // releases the previous application
    app_ = app;
    return *this;
  }
  LockedIpopt(const LockedIpopt&) = delete;
  LockedIpopt& operator=(const LockedIpopt&) = delete;
  ~LockedIpopt() {
    const auto lock = lock_ipopt();
    app_ = nullptr;
  }

  // Holds the lock while the call it forwards runs.
  class Call {
   public:
    explicit Call(Ipopt::IpoptApplication* app) : lock_(lock_ipopt()), app_(app) {}
    Ipopt::IpoptApplication* operator->() const { return app_; }

   private:
    std::unique_lock<std::recursive_mutex> lock_;
    Ipopt::IpoptApplication* app_;
  };
  Call operator->() const { return Call(Ipopt::GetRawPtr(app_)); }

 private:
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app_;
};

}  // namespace dualpeg
