#include "surgauto/camera/percept_json.hpp"

#include "surgauto/io/number_format.hpp"
#include "surgauto/scene/board.hpp"

namespace surgauto::camera {

namespace {

void vec(std::string& out, const Eigen::Vector3d& v) {
  out += '[';
  for (int k = 0; k < 3; ++k) {
    if (k) out += ", ";
    io::append_double(out, v[k]);
  }
  out += ']';
}

const char* colour_or_none(int32_t c) {
  return c >= 0 && c < core::kColourCount ? scene::colour_name(static_cast<scene::Colour>(c)) : "none";
}

}  // namespace

std::string percept_flag_names(uint32_t m) {
  static const char* names[] = {"no_depth",      "no_table",     "ring_missing",  "peg_missing",
                                "unknown_object", "rings_touching", "ring_partial", "tracking_lost",
                                "no_colour",     "pegs_not_calibrated", "object_at_image_edge"};
  std::string out;
  for (int b = 0; b < 11; ++b)
    if (m & (1u << b)) {
      if (!out.empty()) out += ',';
      out += names[b];
    }
  return out;
}

std::string percept_json(const core::Percept& p) {
  std::string out = "{\n  \"time_ns\": " + std::to_string(p.time_ns) + ",\n  \"scene_time_ns\": " +
                    std::to_string(p.scene_time_ns) + ",\n  \"missing\": " + std::to_string(p.missing) +
                    ",\n  \"missing_names\": \"" + percept_flag_names(p.missing) + "\",\n  \"rings\": [";
  bool first = true;
  for (int c = 0; c < static_cast<int>(p.rings.size()); ++c) {
    const auto& r = p.rings[c];
    if (!r.found) continue;
    out += first ? "\n" : ",\n";
    first = false;
    out += "    {\"colour\": \"";
    out += colour_or_none(r.colour);
    out += "\", \"centre\": ";
    vec(out, r.centre);
    out += ", \"axis\": ";
    vec(out, r.axis);
    out += ", \"grasp\": ";
    vec(out, r.grasp);
    out += ", \"points\": " + std::to_string(r.points) + ", \"fit_rms\": ";
    io::append_double(out, r.fit_rms);
    if (r.partial) out += ", \"partial\": true";
    out += '}';
  }
  out += first ? "],\n  \"pegs\": [" : "\n  ],\n  \"pegs\": [";
  first = true;
  for (const auto& g : p.pegs) {
    if (!g.found) continue;
    out += first ? "\n" : ",\n";
    first = false;
    out += "    {\"colour\": \"";
    out += colour_or_none(g.colour);
    out += "\", \"top\": ";
    vec(out, g.top);
    out += '}';
  }
  out += first ? "],\n" : "\n  ],\n";
  out += "  \"tracking\": {\"colour\": \"";
  out += colour_or_none(p.tracked_colour);
  out += "\", \"valid\": ";
  out += p.tracking_valid ? "true" : "false";
  out += ", \"distance_px\": ";
  io::append_double(out, p.tracking_distance_px);
  out += "}\n}\n";
  return out;
}

}  // namespace surgauto::camera
