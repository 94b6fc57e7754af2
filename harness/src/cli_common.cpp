#include "cli_common.hpp"

#include <cmath>
#include <cstdio>
#include <exception>

#include "surgauto/io/input_error.hpp"
#include "surgauto/io/number_format.hpp"

namespace surgauto::harness {

int& command_exit_code() {
  static int code = kExitOk;
  return code;
}

int run_guarded(const std::string& command, const std::function<int()>& body) {
  try {
    return body();
  } catch (const UsageError& e) {
    std::fprintf(stderr, "surgauto %s: usage error: %s\n", command.c_str(), e.what());
    return kExitUsage;
  } catch (const io::InputError& e) {
    std::fprintf(stderr, "surgauto %s: error: %s\n", command.c_str(), e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "surgauto %s: internal error: %s\n", command.c_str(), e.what());
    return kExitInternal;
  }
}

std::vector<double> parse_list(const std::string& option, const std::string& text, std::size_t n) {
  std::vector<double> out;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t comma = text.find(',', pos);
    const std::string field = text.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
    double v = 0;
    if (!io::parse_double(field, v) || !std::isfinite(v))
      throw UsageError(option + ": '" + field + "' is not a finite number (in '" + text + "')");
    out.push_back(v);
    if (comma == std::string::npos) break;
    pos = comma + 1;
  }
  if (out.size() != n)
    throw UsageError(option + ": expected " + std::to_string(n) + " comma-separated numbers, got " +
                     std::to_string(out.size()) + " in '" + text + "'");
  return out;
}

}  // namespace surgauto::harness
