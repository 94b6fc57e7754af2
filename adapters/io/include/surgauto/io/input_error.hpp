#pragma once
// The one error type adapters throw for bad outside input. Its message always starts with the
// place: "file:line:column: what was expected" (line/column omitted when not known), so the CLI
// can print it as the single line of its failure.
#include <cstdint>
#include <stdexcept>
#include <string>

namespace surgauto::io {

class InputError : public std::runtime_error {
 public:
  InputError(std::string file, int64_t line, int64_t column, const std::string& what);
  const std::string& file() const noexcept { return file_; }
  int64_t line() const noexcept { return line_; }      ///< 1-based; 0 when not known
  int64_t column() const noexcept { return column_; }  ///< 1-based; 0 when not known

 private:
  std::string file_;
  int64_t line_;
  int64_t column_;
};

/// The 1-based line of the first occurrence of `token` in `text`; 0 when it is empty or absent.
int64_t line_of(const std::string& text, const std::string& token);

/// The token a JSON reader's message quotes ('...'), e.g. the number of nlohmann's "number
/// overflow parsing '1e999'" (which carries no byte offset); "" when there is none.
std::string quoted_token(const std::string& message);

}  // namespace surgauto::io
