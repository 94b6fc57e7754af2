#include "surgauto/session/session.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <fstream>
#include <sstream>

#include <zstd.h>

#include "surgauto/io/input_error.hpp"
#include "surgauto/io/number_format.hpp"
#include "surgauto/io/read_file.hpp"

namespace surgauto::session {
namespace {

using io::append_double;

bool ends_with(const std::string& s, const char* suffix) {
  const std::size_t n = std::strlen(suffix);
  return s.size() >= n && s.compare(s.size() - n, n, suffix) == 0;
}

void put(std::string& out, double v) {
  out += ' ';
  append_double(out, v);
}
void put(std::string& out, int64_t v) {
  out += ' ';
  out += std::to_string(v);
}

struct Fields {
  const std::string& name;
  int64_t line;
  std::vector<std::string> f;
  std::size_t i = 1;
  [[noreturn]] void fail(const std::string& what) const { throw io::InputError(name, line, 0, what); }
  const std::string& next(const char* what) {
    if (i >= f.size()) fail(std::string("record ends early: expected ") + what);
    return f[i++];
  }
  double num(const char* what) {
    double v = 0;
    const std::string& s = next(what);
    if (!io::parse_double(s, v)) fail(std::string(what) + ": '" + s + "' is not a number");
    return v;
  }
  int64_t integer(const char* what) {
    const double v = num(what);
    // In range before the cast (a cast of a double outside int64_t is undefined).
    if (!(v >= -9.2e18 && v <= 9.2e18) || v != std::floor(v)) fail(std::string(what) + ": expected an integer");
    return static_cast<int64_t>(v);
  }
  int32_t int32(const char* what) {
    const int64_t v = integer(what);
    if (v < INT32_MIN || v > INT32_MAX) fail(std::string(what) + ": " + std::to_string(v) + " is out of range");
    return static_cast<int32_t>(v);
  }
  core::Vec3 vec(const char* what) {
    const double a = num(what), b = num(what), c = num(what);
    return {a, b, c};
  }
  void done() const {
    if (i != f.size()) fail("record has " + std::to_string(f.size() - i) + " unexpected extra field(s)");
  }
};

// Ring and peg slots as a session writes them (each field after a space).
void put_ring(std::string& out, const core::RingPercept& r) {
  put(out, static_cast<int64_t>(r.found));
  put(out, static_cast<int64_t>(r.colour));
  for (int i = 0; i < 3; ++i) put(out, r.centre[i]);
  for (int i = 0; i < 3; ++i) put(out, r.axis[i]);
  for (int i = 0; i < 3; ++i) put(out, r.grasp[i]);
  put(out, static_cast<int64_t>(r.points));
  put(out, r.fit_rms);
  put(out, static_cast<int64_t>(r.partial));
  put(out, static_cast<int64_t>(r.candidate_count));
  for (const auto& c : r.candidates) {
    for (int i = 0; i < 3; ++i) put(out, c.point[i]);
    put(out, c.heading);
    put(out, static_cast<int64_t>(c.checked()));
    put(out, static_cast<int64_t>(c.passed()));
  }
}
void put_peg(std::string& out, const core::PegPercept& g) {
  put(out, static_cast<int64_t>(g.found));
  put(out, static_cast<int64_t>(g.colour));
  for (int i = 0; i < 3; ++i) put(out, g.top[i]);
}
/// Ring and peg slots of a version 2-4 session (the capacities they were written with).
constexpr int64_t kLegacySlots = 4;

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::size_t p = 0;
  while (p < line.size()) {
    while (p < line.size() && line[p] == ' ') ++p;
    std::size_t e = line.find(' ', p);
    if (e == std::string::npos) e = line.size();
    if (e > p) out.push_back(line.substr(p, e - p));
    p = e;
  }
  return out;
}

}  // namespace

std::string format_session(const Session& s) {
  std::string out = "surgauto-session 5\n";
  std::string empty_ring, empty_peg;  // an empty slot's text
  put_ring(empty_ring, core::RingPercept{});
  put_peg(empty_peg, core::PegPercept{});
  for (const auto& [name, text] : s.blobs) out += "blob " + name + " " + std::to_string(text.size()) + "\n" + text + "\n";
  for (std::size_t k = 0; k < s.percepts.size(); ++k) {
    const core::Percept& p = s.percepts[k];
    out += "P";
    put(out, static_cast<int64_t>(k));
    put(out, p.time_ns);
    put(out, p.scene_time_ns);
    put(out, static_cast<int64_t>(p.missing));
    put(out, static_cast<int64_t>(p.tracked_colour));
    put(out, static_cast<int64_t>(p.tracking_valid));
    put(out, p.tracking_distance_px);
    // Version 5: only the slots up to the last one that differs from an empty slot (its text
    // compared with an empty slot's text, so the omitted ones read back exactly).
    std::array<std::string, core::kMaxRings> rings;
    std::size_t ring_slots = 0;
    for (std::size_t i = 0; i < rings.size(); ++i) {
      put_ring(rings[i], p.rings[i]);
      if (rings[i] != empty_ring) ring_slots = i + 1;
    }
    std::array<std::string, core::kMaxPegs> pegs;
    std::size_t peg_slots = 0;
    for (std::size_t i = 0; i < pegs.size(); ++i) {
      put_peg(pegs[i], p.pegs[i]);
      if (pegs[i] != empty_peg) peg_slots = i + 1;
    }
    put(out, static_cast<int64_t>(ring_slots));
    for (std::size_t i = 0; i < ring_slots; ++i) out += rings[i];
    put(out, static_cast<int64_t>(peg_slots));
    for (std::size_t i = 0; i < peg_slots; ++i) out += pegs[i];
    out += '\n';
  }
  for (const auto& t : s.ticks) {
    out += "T";
    put(out, t.time_ns);
    put(out, t.period_ns);
    put(out, static_cast<int64_t>(t.percept));
    for (int i = 0; i < 3; ++i) put(out, t.tcp[i]);
    put(out, t.orientation.w());
    put(out, t.orientation.x());
    put(out, t.orientation.y());
    put(out, t.orientation.z());
    put(out, t.gripper_width);
    put(out, static_cast<int64_t>(t.grasped));
    out += '\n';
  }
  if (s.verdict) {
    const Verdict& v = *s.verdict;
    out += "V ";
    out += core::status_name(v.final_status);
    put(out, static_cast<int64_t>(v.rings_placed));
    put(out, static_cast<int64_t>(v.collisions));
    put(out, static_cast<int64_t>(v.rings.size()));
    out += '\n';
    for (const auto& r : v.rings) {
      out += "R";
      put(out, static_cast<int64_t>(r.colour));
      for (int i = 0; i < 3; ++i) put(out, r.centre[i]);
      for (int i = 0; i < 3; ++i) put(out, r.axis[i]);
      put(out, static_cast<int64_t>(r.on_peg));
      out += '\n';
    }
  }
  return out;
}

Session parse_session(const std::string& text, const std::string& name) {
  Session s;
  std::size_t pos = 0;
  int64_t line_no = 0;
  auto next_line = [&](std::string& line) {
    if (pos >= text.size()) return false;
    std::size_t e = text.find('\n', pos);
    if (e == std::string::npos) e = text.size();
    line = text.substr(pos, e - pos);
    pos = e + 1;
    ++line_no;
    return true;
  };
  std::string line;
  // Version 5 writes only the ring and peg slots in use, each list after its count; version 4
  // added the verdict trailer (V, R); version 3 the ring's partial flag after fit_rms (version 2
  // sessions read with it false). Older versions have no verdict.
  const bool has_line = next_line(line);
  if (!has_line || (line != "surgauto-session 5" && line != "surgauto-session 4" && line != "surgauto-session 3" &&
                    line != "surgauto-session 2"))
    throw io::InputError(name, 1, 1, "not a surgauto session of this version (expected the header 'surgauto-session 5', or 4, 3 or 2)");
  const int version = line.back() - '0';
  const bool v3 = version >= 3;
  const bool v5 = version >= 5;
  int64_t last_time = -1;
  bool first_tick = true;
  int64_t verdict_line = 0;       // line of the V record, 0: none yet
  std::size_t rings_expected = 0; // R records the V record announced
  while (next_line(line)) {
    if (line.empty()) continue;
    Fields f{name, line_no, split(line)};
    if (f.f.empty()) f.fail("a line of spaces (expected a blob, P or T record)");
    const std::string& kind = f.f[0];
    if (verdict_line != 0 && kind != "R")
      f.fail("record '" + kind + "' after the verdict (the V and R records end a session)");
    if (kind == "blob") {
      const std::string blob = f.next("blob name");
      const int64_t n = f.integer("blob size");
      f.done();
      if (n < 0 || pos + static_cast<std::size_t>(n) > text.size()) f.fail("blob '" + blob + "' runs past the end of the file");
      s.blobs[blob] = text.substr(pos, static_cast<std::size_t>(n));
      for (int64_t i = 0; i < n; ++i)
        if (text[pos + static_cast<std::size_t>(i)] == '\n') ++line_no;
      pos += static_cast<std::size_t>(n) + 1;
      ++line_no;
    } else if (kind == "P") {
      const int64_t k = f.integer("percept index");
      if (k != static_cast<int64_t>(s.percepts.size())) f.fail("percept index " + std::to_string(k) + " out of order");
      core::Percept p;
      p.time_ns = f.integer("time_ns");
      p.scene_time_ns = f.integer("scene_time_ns");
      {
        const int64_t m = f.integer("missing");
        if (m < 0 || m > static_cast<int64_t>(UINT32_MAX)) f.fail("missing: " + std::to_string(m) + " is not a 32-bit flag set");
        p.missing = static_cast<uint32_t>(m);
      }
      p.tracked_colour = f.int32("tracked_colour");
      p.tracking_valid = f.integer("tracking_valid") != 0;
      p.tracking_distance_px = f.num("tracking_distance_px");
      // Versions 2-4 hold kLegacySlots ring and peg slots; version 5 says how many it holds.
      const int64_t ring_slots = v5 ? f.integer("ring slots") : kLegacySlots;
      if (ring_slots < 0 || ring_slots > core::kMaxRings)
        f.fail("ring slots: " + std::to_string(ring_slots) + " is out of range (0 .. kMaxRings = " + std::to_string(core::kMaxRings) + ")");
      for (int64_t i = 0; i < ring_slots; ++i) {
        core::RingPercept& r = p.rings[static_cast<std::size_t>(i)];
        r.found = f.integer("ring found") != 0;
        r.colour = f.int32("ring colour");
        r.centre = f.vec("ring centre");
        r.axis = f.vec("ring axis");
        r.grasp = f.vec("ring grasp");
        r.points = f.int32("ring points");
        r.fit_rms = f.num("ring fit_rms");
        if (v3) r.partial = f.integer("ring partial") != 0;
        r.candidate_count = f.int32("ring candidate_count");
        if (r.candidate_count < 0 || r.candidate_count > core::kMaxGraspCandidates) f.fail("ring candidate_count out of range");
        for (auto& c : r.candidates) {
          c.point = f.vec("candidate point");
          c.heading = f.num("candidate heading");
          const bool checked = f.integer("candidate checked") != 0;
          c.verdict = core::make_verdict(checked, f.integer("candidate reachable") != 0);
        }
      }
      const int64_t peg_slots = v5 ? f.integer("peg slots") : kLegacySlots;
      if (peg_slots < 0 || peg_slots > core::kMaxPegs)
        f.fail("peg slots: " + std::to_string(peg_slots) + " is out of range (0 .. kMaxPegs = " + std::to_string(core::kMaxPegs) + ")");
      for (int64_t i = 0; i < peg_slots; ++i) {
        core::PegPercept& g = p.pegs[static_cast<std::size_t>(i)];
        g.found = f.integer("peg found") != 0;
        g.colour = f.int32("peg colour");
        g.top = f.vec("peg top");
      }
      f.done();
      s.percepts.push_back(p);
    } else if (kind == "T") {
      SessionTick t;
      t.time_ns = f.integer("time_ns");
      t.period_ns = f.integer("period_ns");
      if (!first_tick && t.time_ns < last_time)
        f.fail("time " + std::to_string(t.time_ns) + " ns runs backwards (the previous tick was at " + std::to_string(last_time) + " ns)");
      last_time = t.time_ns;
      first_tick = false;
      t.percept = f.int32("percept index");
      if (t.percept >= static_cast<int32_t>(s.percepts.size()) || t.percept < -1) f.fail("unknown percept index");
      t.tcp = f.vec("tcp");
      {
        const double w = f.num("tcp qw"), x = f.num("tcp qx"), y = f.num("tcp qy"), z = f.num("tcp qz");
        t.orientation = core::Quat(w, x, y, z);
      }
      t.gripper_width = f.num("gripper width");
      t.grasped = f.integer("grasped") != 0;
      f.done();
      s.ticks.push_back(t);
    } else if (kind == "V") {
      if (version < 4) f.fail("a version " + std::to_string(version) + " session has no verdict record (V is version 4)");
      if (s.verdict) f.fail("a second verdict record");
      Verdict v;
      const std::string status = f.next("final status");
      bool known = false;
      for (int32_t c = -64; c <= 64 && !known; ++c)
        if (status == core::status_name(static_cast<core::Status>(c))) {
          v.final_status = static_cast<core::Status>(c);
          known = true;
        }
      if (!known || status == "unknown") f.fail("final status: '" + status + "' is not a status name");
      const int64_t placed = f.integer("rings placed");
      const int64_t collisions = f.integer("collisions");
      const int64_t count = f.integer("ring count");
      f.done();
      if (count < 0 || count > core::kMaxRings) f.fail("ring count out of range (0 .. " + std::to_string(core::kMaxRings) + ")");
      if (placed < 0 || placed > count) f.fail("rings placed out of range (0 .. the ring count)");
      if (collisions < 0 || collisions > INT32_MAX) f.fail("collisions out of range");
      v.rings_placed = static_cast<int32_t>(placed);
      v.collisions = static_cast<int32_t>(collisions);
      s.verdict = v;
      verdict_line = line_no;
      rings_expected = static_cast<std::size_t>(count);
    } else if (kind == "R") {
      if (!s.verdict) f.fail("a verdict ring record before the verdict (V)");
      if (s.verdict->rings.size() >= rings_expected)
        f.fail("more verdict ring records than the verdict's ring count " + std::to_string(rings_expected));
      VerdictRing r;
      const int64_t colour = f.integer("ring colour");
      if (colour < 0 || colour >= core::kColourCount) f.fail("ring colour out of range");
      r.colour = static_cast<int32_t>(colour);
      r.centre = f.vec("ring centre");
      r.axis = f.vec("ring axis");
      const int64_t on = f.integer("ring on its peg");
      if (on != 0 && on != 1) f.fail("ring on its peg: expected 0 or 1");
      r.on_peg = on == 1;
      f.done();
      s.verdict->rings.push_back(r);
    } else {
      f.fail("unknown record '" + kind + "' (expected blob, P, T, V or R)");
    }
  }
  if (s.verdict && s.verdict->rings.size() != rings_expected)
    throw io::InputError(name, verdict_line, 0,
                         "the verdict announces " + std::to_string(rings_expected) + " ring record(s), the file ends after " +
                             std::to_string(s.verdict->rings.size()));
  return s;
}

core::ControllerInput input_of(const Session& s, const SessionTick& t) {
  core::ControllerInput in;
  in.period_ns = t.period_ns;
  in.robot.time_ns = t.time_ns;
  in.robot.tcp_position = t.tcp;
  in.robot.tcp_orientation = t.orientation;
  in.robot.gripper_width = t.gripper_width;
  in.robot.gripper_grasped = t.grasped;
  if (t.percept >= 0) in.percept = s.percepts[static_cast<std::size_t>(t.percept)];
  return in;
}

SessionTick tick_of(const core::ControllerInput& in, int64_t time_ns, int32_t percept_index) {
  SessionTick t;
  t.time_ns = time_ns;
  t.period_ns = in.period_ns;
  t.percept = percept_index;
  t.tcp = in.robot.tcp_position;
  t.orientation = in.robot.tcp_orientation;
  t.gripper_width = in.robot.gripper_width;
  t.grasped = in.robot.gripper_grasped;
  return t;
}

std::string format_output(const core::ControllerOutput& o, const std::vector<std::string>& action_names) {
  std::string out = std::to_string(o.time_ns);
  out += ' ';
  out += core::status_name(o.status);
  out += ' ';
  out += o.action >= 0 && static_cast<std::size_t>(o.action) < action_names.size()
             ? action_names[static_cast<std::size_t>(o.action)]
             : "action" + std::to_string(static_cast<int>(o.action));
  put(out, static_cast<int64_t>(o.target_ring));
  put(out, static_cast<int64_t>(o.target_peg));
  put(out, static_cast<int64_t>(o.phase));
  for (int i = 0; i < 3; ++i) put(out, o.setpoint.position[i]);
  put(out, o.setpoint.orientation.w());
  put(out, o.setpoint.orientation.x());
  put(out, o.setpoint.orientation.y());
  put(out, o.setpoint.orientation.z());
  for (int i = 0; i < 3; ++i) put(out, o.linear_velocity[i]);
  for (int i = 0; i < 3; ++i) put(out, o.angular_velocity[i]);
  put(out, static_cast<int64_t>(o.gripper));
  put(out, static_cast<int64_t>(o.gripper_event));
  put(out, o.gripper_width);
  put(out, static_cast<int64_t>(o.track_colour));
  put(out, static_cast<int64_t>(o.decided_by));
  out += ' ';
  if (o.fired_count == 0) out += '-';
  for (int i = 0; i < o.fired_count; ++i) {
    if (i) out += ',';
    out += std::to_string(o.fired[static_cast<std::size_t>(i)]);
  }
  put(out, static_cast<int64_t>(o.clamped_mask));
  return out;
}

const std::vector<std::string>& output_field_names() {
  static const std::vector<std::string> names = {
      "time_ns",      "status",        "action",        "target_ring",   "target_peg",    "phase",
      "setpoint.x",   "setpoint.y",    "setpoint.z",    "setpoint.qw",   "setpoint.qx",   "setpoint.qy",
      "setpoint.qz",  "velocity.x",    "velocity.y",    "velocity.z",    "angular.x",     "angular.y",
      "angular.z",    "gripper",       "gripper_event", "gripper_width", "track_colour",  "decided_by",
      "fired",        "clamped_mask"};
  return names;
}

std::string decode_text(const std::string& data, const std::string& name) {
  if (!ends_with(name, ".zst")) return data;
  // Streamed, so that what is allocated follows what the frame really holds, not the size its
  // header claims.
  constexpr std::size_t kMaxText = std::size_t{1} << 31;
  const unsigned long long declared = ZSTD_getFrameContentSize(data.data(), data.size());
  if (declared == ZSTD_CONTENTSIZE_ERROR || declared == ZSTD_CONTENTSIZE_UNKNOWN || declared > kMaxText)
    throw io::InputError(name, 0, 0, "not a zstd frame with a known size");
  const std::unique_ptr<ZSTD_DCtx, std::size_t (*)(ZSTD_DCtx*)> d(ZSTD_createDCtx(), ZSTD_freeDCtx);
  if (!d) throw std::bad_alloc();
  std::string out;
  out.reserve(std::min<std::size_t>(static_cast<std::size_t>(declared), std::size_t{1} << 26));
  std::string chunk(ZSTD_DStreamOutSize(), '\0');
  ZSTD_inBuffer in{data.data(), data.size(), 0};
  for (;;) {
    ZSTD_outBuffer o{chunk.data(), chunk.size(), 0};
    const std::size_t r = ZSTD_decompressStream(d.get(), &o, &in);
    if (ZSTD_isError(r)) throw io::InputError(name, 0, 0, std::string("zstd: ") + ZSTD_getErrorName(r));
    if (out.size() + o.pos > declared)
      throw io::InputError(name, 0, 0, "zstd: the frame holds more than the " + std::to_string(declared) + " bytes it declares");
    out.append(chunk.data(), o.pos);
    if (r == 0) break;
    if (in.pos == in.size && o.pos < o.size) throw io::InputError(name, 0, 0, "zstd: the frame is truncated");
  }
  if (in.pos != in.size) throw io::InputError(name, 0, 0, "zstd: data after the end of the frame");
  if (out.size() != declared)
    throw io::InputError(name, 0, 0, "zstd: the frame holds " + std::to_string(out.size()) + " bytes, its header declares " +
                                         std::to_string(declared));
  return out;
}

std::string read_text(const std::string& path) {
  return decode_text(io::read_input_file(path), path);
}

void write_text(const std::string& path, const std::string& text) {
  std::string data = text;
  if (ends_with(path, ".zst")) {
    data.resize(ZSTD_compressBound(text.size()));
    const std::size_t n = ZSTD_compress(data.data(), data.size(), text.data(), text.size(), 19);
    if (ZSTD_isError(n)) throw io::InputError(path, 0, 0, std::string("zstd: ") + ZSTD_getErrorName(n));
    data.resize(n);
  }
  std::ofstream out(path, std::ios::binary);
  if (!out || !(out << data)) throw io::InputError(path, 0, 0, "cannot write file");
}

}  // namespace surgauto::session
