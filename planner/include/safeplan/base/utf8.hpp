#pragma once
// UTF-8 as RFC 3629 defines it: no overlong forms, no surrogates, nothing beyond U+10FFFF.
// One definition for what an error message may print as is (printableLine) and for what
// the URDF reader accepts as text.
#include <cstddef>
#include <string_view>

namespace safeplan {

/// The length (1 to 4) of the valid UTF-8 sequence that starts at text[i], or 0 when none
/// does (a stray continuation byte, an overlong form, a surrogate, beyond U+10FFFF, or a
/// sequence cut short by the end of `text`). Precondition: i < text.size().
std::size_t utf8SequenceLength(std::string_view text, std::size_t i);

/// The offset of the first byte of `text` that does not start a valid UTF-8 sequence, or
/// std::string_view::npos when `text` is valid UTF-8 throughout.
std::size_t firstInvalidUtf8(std::string_view text);

}  // namespace safeplan
