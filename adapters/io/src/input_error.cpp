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

}  // namespace surgauto::io
