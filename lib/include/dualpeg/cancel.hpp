// dualpeg — cooperative cancellation of the long loops (insertion steps,
// envelope samples, depth sweeps, the numeric check of the paper).
//
// A front end that must stay interruptible while a computation runs (the
// Python module: Ctrl-C, with the GIL released) installs a check for the
// calling thread with a CancelScope; the loops call poll_cancel() once per
// iteration, which calls the check at most every kCancelInterval and throws
// Cancelled when it says stop. Without a scope poll_cancel() costs one
// thread-local load (the CLI dies of SIGINT through its signal guard).
//
// Worker threads of a computation join the caller's scope with a CancelJoin:
// there poll_cancel() only reads the caller's stop flag (the check belongs to
// the thread that installed it: Python runs signal handlers on its main thread).
#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <stdexcept>

namespace dualpeg {

class Cancelled : public std::runtime_error {
 public:
  Cancelled() : std::runtime_error("cancelled") {}
};

inline constexpr std::chrono::milliseconds kCancelInterval{20};

struct CancelState {
  std::function<bool()> check;  // true = stop
  std::atomic<bool> stop{false};
  std::chrono::steady_clock::time_point next{};
};

class CancelScope {
 public:
  explicit CancelScope(std::function<bool()> check);
  ~CancelScope();
  CancelScope(const CancelScope&) = delete;
  CancelScope& operator=(const CancelScope&) = delete;
  // The scope the calling thread polls (nullptr for none): for a CancelJoin.
  static CancelState* current();

 private:
  CancelState state_;
  CancelState* outer_;
  bool outer_owned_;
};

class CancelJoin {
 public:
  explicit CancelJoin(CancelState* state);
  ~CancelJoin();
  CancelJoin(const CancelJoin&) = delete;
  CancelJoin& operator=(const CancelJoin&) = delete;

 private:
  CancelState* outer_;
  bool outer_owned_;
};

// Throws Cancelled when the computation of this thread is to stop.
void poll_cancel();

}  // namespace dualpeg
