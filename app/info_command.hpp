// SPDX-License-Identifier: MIT
#pragma once

namespace wardtone::app {

// `wardtone info [options] FILE...`: what each picture holds (describe()),
// as lines or --json. argv[0] is "info". Returns the exit status.
int run_info(int argc, char** argv);

}  // namespace wardtone::app
