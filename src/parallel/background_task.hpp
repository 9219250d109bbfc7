// SPDX-License-Identifier: MIT
// Internal: one piece of work that runs on the pool while its caller goes
// on (a PNG batch compressed while the next band is decoded and mapped),
// so that a stage's last pieces no longer leave the other threads waiting
// for it. wait() rethrows what the work threw.
#pragma once

#include <tbb/task_group.h>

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

  // Starts `body` (after the running one has been waited for).
  template <typename Body>
  void start(Body&& body) {
    wait();
    running_ = true;
    group_.run(std::forward<Body>(body));
  }

  bool running() const { return running_; }

  void wait() {
    if (!running_) return;
    running_ = false;
    group_.wait();
  }

 private:
  tbb::task_group group_;
  bool running_ = false;
};

}  // namespace wardtone::parallel
