#pragma once
// Numbers in text that round-trip exactly: the shortest decimal that parses back to the same
// double (std::to_chars), so that a byte comparison of two files is a bit comparison.
#include <string>
#include <string_view>

namespace surgauto::io {

/// Shortest round-trip decimal of v ("nan", "inf", "-inf" for non-finite values).
std::string format_double(double v);

/// Appends format_double(v) to out without a temporary.
void append_double(std::string& out, double v);

/// Parses a whole field as a double (no leading/trailing junk). Accepts what format_double
/// writes plus ordinary decimal/scientific forms. Returns false on failure.
bool parse_double(std::string_view text, double& out) noexcept;

}  // namespace surgauto::io
