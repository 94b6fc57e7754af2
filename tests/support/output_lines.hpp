#pragma once
// Reading back the fields of recorded output lines (session::format_output) that the limit and
// rate checks need: time, set-point position and orientation.
#include <cstdlib>
#include <string>
#include <vector>

#include "surgauto/core/pose.hpp"

namespace surgauto::testing {

struct OutputSample {
  int64_t time_ns = 0;
  std::string status, action;
  int phase = 0;
  core::Pose setpoint;
};

inline OutputSample parse_output_line(const std::string& line) {
  std::vector<std::string> f;
  std::size_t p = 0;
  while (p < line.size()) {
    std::size_t e = line.find(' ', p);
    if (e == std::string::npos) e = line.size();
    f.push_back(line.substr(p, e - p));
    p = e + 1;
  }
  OutputSample s;
  if (f.size() < 13) return s;
  s.time_ns = std::atoll(f[0].c_str());
  s.status = f[1];
  s.action = f[2];
  s.phase = std::atoi(f[5].c_str());
  s.setpoint.position = core::Vec3(std::strtod(f[6].c_str(), nullptr), std::strtod(f[7].c_str(), nullptr), std::strtod(f[8].c_str(), nullptr));
  s.setpoint.orientation = core::Quat(std::strtod(f[9].c_str(), nullptr), std::strtod(f[10].c_str(), nullptr),
                                      std::strtod(f[11].c_str(), nullptr), std::strtod(f[12].c_str(), nullptr));
  return s;
}

}  // namespace surgauto::testing
