// SPDX-License-Identifier: MIT
#pragma once

namespace wardtone::testing {

// Starts a slow conversion (36 megapixels of new-RLE Radiance into a PNG),
// waits until its output's temporary exists, sends it `signal_number` (with
// that signal's default action restored in the child, whatever ran the
// tests) and expects the process to die of it with no temporary left behind.
// Reports through GoogleTest assertions.
void expect_signal_removes_temporary(int signal_number);

}  // namespace wardtone::testing
