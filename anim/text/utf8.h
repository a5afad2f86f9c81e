#pragma once
// UTF-8 decoding for script lines. Invalid input (bad lead/continuation bytes, overlong forms,
// surrogates, code points above U+10FFFF, truncated sequences) is rejected with InputError.
#include <string>
#include <string_view>

namespace mien::anim {

// Decodes `bytes` to code points. On invalid UTF-8 throws
// InputError(file, line, "invalid UTF-8 at byte N"), N being the 1-based byte offset in `bytes`
// of the first byte of the bad sequence.
std::u32string decode_utf8(std::string_view bytes, const std::string& file, int line);

// Encodes one code point / a string of them (the caller guarantees they are valid scalars).
std::string encode_utf8(char32_t c);
std::string encode_utf8(std::u32string_view s);

// Full-width ASCII forms (U+FF01-FF5E) as their ASCII counterparts ("３" -> "3"); others unchanged.
char32_t fold_full_width(char32_t c);

// "U+4E0A" style name, at least four hex digits.
std::string codepoint_name(char32_t c);

}  // namespace mien::anim
