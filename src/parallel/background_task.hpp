// SPDX-License-Identifier: MIT
// Internal: one piece of work that runs on the pool while its caller goes
// on (a PNG batch compressed while the next band is decoded and mapped),
// so that a stage's last pieces no longer leave the other threads waiting
// for it. wait() rethrows what the work threw.
#pragma once

#include <tbb/task_arena.h>
#include <tbb/task_group.h>

#include <optional>
#include <stdexcept>
#include <utility>

namespace wardtone::parallel {

class BackgroundTask {
 public:
  BackgroundTask() = default;
  BackgroundTask(const BackgroundTask&) = delete;
  BackgroundTask& operator=(const BackgroundTask&) = delete;
  // An abandoned task is still waited for: it may use its owner's members.
  // noexcept, though tbb::task_group's destructor is not: after the wait it
  // has nothing left to throw for.
  ~BackgroundTask() noexcept {
    try {
      wait();
    } catch (...) {  // its owner is being destroyed: there is no one to tell
    }
  }

  // Starts `body` (after the running one has been waited for) in the
  // calling thread's arena.
  template <typename Body>
  void start(Body&& body) {
    wait();
    arena_.emplace(tbb::task_arena::attach{});
    group_.run(std::forward<Body>(body));
    running_ = true;
  }

  bool running() const { return running_; }

  // Waits in the arena the work was started in: a caller in another arena
  // would otherwise wait for work that only that arena's threads run (an
  // arena of one thread has no others, and the wait never ended).
  void wait() {
    if (!running_) return;
    running_ = false;
    tbb::task_group_status status = tbb::not_complete;
    arena_->execute([&] { status = group_.wait(); });
    if (status == tbb::canceled) throw std::runtime_error("background work was cancelled before it was done");
  }

 private:
  tbb::task_group group_;
  std::optional<tbb::task_arena> arena_;
  bool running_ = false;
};

}  // namespace wardtone::parallel
