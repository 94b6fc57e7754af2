#include "surgauto/io/input_error.hpp"

namespace surgauto::io {
namespace {
std::string place(const std::string& file, int64_t line, int64_t column) {
  std::string s = file.empty() ? std::string("<input>") : file;
  if (line > 0) {
    s += ':' + std::to_string(line);
    if (column > 0) s += ':' + std::to_string(column);
  }
  return s;
}
}  // namespace

InputError::InputError(std::string file, int64_t line, int64_t column, const std::string& what)
    : std::runtime_error(place(file, line, column) + ": " + what),
      file_(std::move(file)),
      line_(line),
      column_(column) {}

int64_t line_of(const std::string& text, const std::string& token) {
  if (token.empty()) return 0;
  const std::size_t at = text.find(token);
  if (at == std::string::npos) return 0;
  int64_t line = 1;
  for (std::size_t i = 0; i < at; ++i) line += text[i] == '\n';
  return line;
}

std::string quoted_token(const std::string& message) {
  const std::size_t a = message.find('\''), b = message.rfind('\'');
  return a != std::string::npos && b > a + 1 ? message.substr(a + 1, b - a - 1) : std::string();
}

}  // namespace surgauto::io
