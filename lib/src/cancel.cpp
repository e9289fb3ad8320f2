#include "dualpeg/cancel.hpp"

#include <utility>

namespace dualpeg {

namespace {
thread_local CancelState* tl_state = nullptr;
thread_local bool tl_owner = false;  // this thread installed tl_state (may call its check)
}  // namespace

CancelScope::CancelScope(std::function<bool()> check) : outer_(tl_state), outer_owned_(tl_owner) {
  state_.check = std::move(check);
  tl_state = &state_;
  tl_owner = true;
}

CancelScope::~CancelScope() {
  tl_state = outer_;
  tl_owner = outer_owned_;
}

CancelState* CancelScope::current() { return tl_state; }

CancelJoin::CancelJoin(CancelState* state) : outer_(tl_state), outer_owned_(tl_owner) {
  tl_state = state;
  tl_owner = false;
}

CancelJoin::~CancelJoin() {
  tl_state = outer_;
  tl_owner = outer_owned_;
}

void poll_cancel() {
  CancelState* s = tl_state;
  if (!s) return;
  if (s->stop.load(std::memory_order_relaxed)) throw Cancelled();
  if (!tl_owner) return;
  const auto now = std::chrono::steady_clock::now();
  if (now < s->next) return;
  s->next = now + kCancelInterval;
  if (s->check && s->check()) {
    s->stop.store(true, std::memory_order_relaxed);
    throw Cancelled();
  }
}

}  // namespace dualpeg
