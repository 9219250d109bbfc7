// SPDX-License-Identifier: MIT
// A temporary file that has no name from the moment it exists: it vanishes
// with its descriptor, whatever way the process ends, so no signal handler
// or exit path has to remember it.
#pragma once

#include <string>

namespace wardtone::io {

// A read-write descriptor of a new, already unlinked file in $TMPDIR (else
// /tmp). Throws IoError naming `subject`, saying it was wanted `for_what`.
int unlinked_temporary(const std::string& subject, const std::string& for_what);

}  // namespace wardtone::io
