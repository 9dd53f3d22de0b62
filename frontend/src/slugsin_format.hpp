// What the slugsin reader and writer share.
#pragma once

#include <string>
#include <string_view>

namespace gr1x::slugsin {

// The declaration sections; the formula sections are slugsin_section(part).
inline constexpr const char* kInputHeader = "[INPUT]";
inline constexpr const char* kOutputHeader = "[OUTPUT]";

inline std::string quoted(std::string_view s) { return "'" + std::string(s) + "'"; }

}  // namespace gr1x::slugsin
