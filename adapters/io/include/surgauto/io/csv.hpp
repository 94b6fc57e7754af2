#pragma once
// Demonstration and trajectory CSV files.
//   Demonstration: a header row "t,x,y,z", then one row per sample: time in seconds (strictly
//   increasing), position in metres. Lines starting with '#' are comments (fixtures use one to
//   name the command that regenerates them); blank lines are ignored.
//   Trajectory: header "t,x,y,z,vx,vy,vz", numbers in shortest round-trip form.
// Every defect is reported as io::InputError with file, line and column.
#include <string>
#include <vector>

#include "surgauto/core/dmp_learning.hpp"

namespace surgauto::io {

struct Demonstration {
  std::string source;      ///< file it came from (for messages)
  std::vector<double> t;   ///< seconds
  std::vector<double> x;   ///< 3 per sample, row-major
  int samples() const { return static_cast<int>(t.size()); }
  core::DemonstrationView view() const { return {t.data(), x.data(), samples()}; }
};

/// Reads a demonstration CSV; throws InputError (file:line:column: what) on any defect: missing
/// or wrong header, wrong field count, a field that is not a finite number, time not strictly
/// increasing, fewer than two samples.
Demonstration read_demonstration(const std::string& path);
/// Same, from text (name used in messages).
Demonstration parse_demonstration(const std::string& text, const std::string& name);

/// Writes a demonstration CSV (with optional leading comment lines, each without '#').
void write_demonstration(const std::string& path, const Demonstration& demo,
                         const std::vector<std::string>& comments = {});

struct TrajectorySample {
  double t;
  core::Vec3 x, v;
};
/// Writes "t,x,y,z,vx,vy,vz" rows; throws InputError if the file cannot be written.
void write_trajectory(const std::string& path, const std::vector<TrajectorySample>& samples);
/// Formats the same text (for tests and golden files).
std::string format_trajectory(const std::vector<TrajectorySample>& samples);

}  // namespace surgauto::io
