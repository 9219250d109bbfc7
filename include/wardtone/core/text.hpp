// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// Text that comes from files and paths is bytes: a file name, a Radiance
/// VIEW line or an OpenEXR channel name may hold any of them. Whatever
/// leaves wardtone as JSON, HTML or on a terminal passes through here, so
/// that invalid UTF-8 cannot break a report and no name can drive the
/// user's terminal.

#include <string>
#include <string_view>

namespace wardtone {

/// The text with every byte that is not part of a well-formed UTF-8
/// sequence (RFC 3629: no overlongs, surrogates or code points past
/// U+10FFFF) replaced by U+FFFD, the replacement character, which marks it.
std::string valid_utf8(std::string_view bytes);

/// valid_utf8, then every control character (C0 but tab, DEL, and C1)
/// written as a visible escape such as "\x1b" or "\u009b", so that printing
/// the text cannot move the cursor, set the title or change colours.
std::string terminal_text(std::string_view bytes);

}  // namespace wardtone
