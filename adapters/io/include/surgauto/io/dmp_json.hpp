#pragma once
// The DMP file (*.dmp.json): every parameter needed to reproduce a rollout bit for bit.
//   {
//     "format": "surgauto.dmp", "version": 1, "gesture": "CarryAndLeave",
//     "alpha": 3, "stiffness": [1050, 1050, 1050], "tolerance": 0.05, "basis_count": 50,
//     "invariance": "heading" | "similarity" | "none",
//     "reference_direction": [ex, ey, ez], "mean_start": [...], "mean_goal": [...],
//     "mean_duration": 2.4, "demo_count": 15, "fit_rms": 1e-4,
//     "weights": [[w0x, w0y, w0z], ...]          // basis_count rows
//   }
// Numbers are written in shortest round-trip form. The basis centres and widths are not stored:
// they follow from alpha and basis_count (forcing_term.hpp). Unknown keys, a wrong format or
// version, missing or ill-typed values and non-finite numbers are InputErrors naming the file.
#include <string>

#include "surgauto/core/dmp_model.hpp"

namespace surgauto::io {

struct DmpFile {
  std::string gesture;  ///< free text, e.g. "MoveAndGrasp"
  core::DmpModel model;
  double fit_rms = 0;
};

inline constexpr int kDmpFormatVersion = 1;

std::string format_dmp(const DmpFile& file);
DmpFile parse_dmp(const std::string& text, const std::string& name);
DmpFile read_dmp(const std::string& path);
void write_dmp(const std::string& path, const DmpFile& file);

}  // namespace surgauto::io
