#include "surgauto/scene/board.hpp"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "surgauto/io/input_error.hpp"
#include "surgauto/io/read_file.hpp"
#include "surgauto/scene/yaml_reader.hpp"

namespace surgauto::scene {

const char* colour_name(Colour c) noexcept {
  switch (c) {
    case Colour::kRed: return "red";
    case Colour::kGreen: return "green";
    case Colour::kBlue: return "blue";
    case Colour::kYellow: return "yellow";
    case Colour::kCyan: return "cyan";
    case Colour::kMagenta: return "magenta";
    case Colour::kPurple: return "purple";
  }
  return "unknown";
}

std::optional<Colour> colour_from_name(const std::string& name) {
  for (int i = 0; i < kColourCount; ++i)
    if (name == colour_name(static_cast<Colour>(i))) return static_cast<Colour>(i);
  return std::nullopt;
}

std::array<unsigned char, 3> colour_rgb(Colour c) noexcept {
  switch (c) {
    case Colour::kRed: return {200, 30, 35};
    case Colour::kGreen: return {30, 160, 60};
    case Colour::kBlue: return {30, 70, 200};
    case Colour::kYellow: return {220, 200, 30};
    case Colour::kCyan: return {20, 185, 200};     // hue 184
    case Colour::kMagenta: return {205, 25, 170};  // hue 312
    case Colour::kPurple: return {120, 30, 210};   // hue 270
  }
  return {128, 128, 128};
}

Eigen::Isometry3d look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                          const Eigen::Vector3d& up) {
  const Eigen::Vector3d z = (target - eye).normalized();  // optical axis
  Eigen::Vector3d x = z.cross(up);                         // image right
  if (x.norm() < 1e-9) x = z.cross(Eigen::Vector3d::UnitX());
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);  // image down
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear().col(0) = x;
  pose.linear().col(1) = y;
  pose.linear().col(2) = z;
  pose.translation() = eye;
  return pose;
}

Board paper_board() {
  Board b;
  // Rings in a row in front of the robot; pegs: red to the side of its ring, blue far on the
  // diagonal, green in front (further from the robot along x).
  Ring red, green, blue;
  red.colour = Colour::kRed;
  red.centre = {0.42, 0.12, 0.006};
  blue.colour = Colour::kBlue;
  blue.centre = {0.42, 0.0, 0.006};
  green.colour = Colour::kGreen;
  green.centre = {0.42, -0.12, 0.006};
  b.rings = {red, blue, green};
  Peg pr, pb, pg;
  pr.colour = Colour::kRed;
  pr.base = {0.42, 0.25, 0.0};
  pb.colour = Colour::kBlue;
  pb.base = {0.62, -0.22, 0.0};
  pg.colour = Colour::kGreen;
  pg.base = {0.60, -0.12, 0.0};
  b.pegs = {pr, pb, pg};
  b.camera.look({0.95, 0.0, 0.55}, {0.5, 0.0, 0.0});
  return b;
}

namespace {

using Ctx = YamlReader;

Board parse_node(const YAML::Node& root, const Ctx& ctx) {
  Board b;
  b.pegs.clear();
  b.rings.clear();
  ctx.keys(root, "board", {"table_height", "workspace", "pegs", "rings", "camera"});
  if (root["table_height"]) b.table_height = ctx.number(root["table_height"], "table_height");
  if (const auto ws = root["workspace"]) {
    ctx.keys(ws, "workspace", {"min", "max"});
    if (!ws["min"] || !ws["max"]) ctx.fail(ws, "workspace: needs both min and max");
    b.workspace_min = ctx.vec(ws["min"], "workspace.min", false, 0);
    b.workspace_max = ctx.vec(ws["max"], "workspace.max", false, 0);
    if (!(b.workspace_min.array() < b.workspace_max.array()).all())
      ctx.fail(ws, "workspace: min must be below max on every axis");
  }
  const auto pegs = root["pegs"];
  if (pegs) {
    if (!pegs.IsSequence()) ctx.fail(pegs, "pegs: expected a list");
    for (const auto& p : pegs) {
      ctx.keys(p, "peg", {"colour", "base", "radius", "height", "name"});
      Peg peg;
      if (!p["colour"] || !p["base"]) ctx.fail(p, "peg: needs colour and base");
      peg.colour = ctx.colour(p["colour"], "peg.colour");
      peg.base = ctx.vec(p["base"], "peg.base", true, b.table_height);
      if (p["radius"]) peg.radius = ctx.positive(p["radius"], "peg.radius");
      if (p["height"]) peg.height = ctx.positive(p["height"], "peg.height");
      if (p["name"]) {
        if (!p["name"].IsScalar() || p["name"].Scalar().empty()) ctx.fail(p["name"], "peg.name: expected a name");
        peg.name = p["name"].Scalar();
        if (colour_from_name(peg.name)) ctx.fail(p["name"], "peg.name: '" + peg.name + "' is a colour; name it otherwise");
      }
      for (const auto& q : b.pegs) {
        if (q.colour == peg.colour && (q.name.empty() || peg.name.empty()))
          ctx.fail(p, std::string("peg: a second ") + colour_name(peg.colour) + " peg (pegs of one colour need a name each)");
        if (!peg.name.empty() && q.name == peg.name) ctx.fail(p, "peg: a second peg named '" + peg.name + "'");
      }
      if (static_cast<int>(b.pegs.size()) >= kMaxPegSlots)
        ctx.fail(p, "pegs: more than " + std::to_string(kMaxPegSlots) + " pegs");
      b.pegs.push_back(peg);
    }
  }
  const auto rings = root["rings"];
  if (rings) {
    if (!rings.IsSequence()) ctx.fail(rings, "rings: expected a list");
    for (const auto& r : rings) {
      ctx.keys(r, "ring", {"colour", "centre", "axis", "major_radius", "minor_radius", "target"});
      Ring ring;
      if (!r["colour"] || !r["centre"]) ctx.fail(r, "ring: needs colour and centre");
      ring.colour = ctx.colour(r["colour"], "ring.colour");
      if (const auto t = r["target"]) {
        if (!t.IsScalar()) ctx.fail(t, "ring.target: expected a peg's colour or name");
        const int slot = slot_of_peg(b, t.Scalar());
        if (slot < 0) {
          const auto c = colour_from_name(t.Scalar());
          ctx.fail(t, c ? "ring.target: several pegs are " + t.Scalar() + "; name one of them"
                        : "ring.target: no peg named '" + t.Scalar() + "' and no such colour");
        }
        ring.target = slot;
      }
      if (r["major_radius"]) ring.major_radius = ctx.positive(r["major_radius"], "ring.major_radius");
      if (r["minor_radius"]) ring.minor_radius = ctx.positive(r["minor_radius"], "ring.minor_radius");
      if (ring.minor_radius >= ring.major_radius) ctx.fail(r, "ring: minor_radius must be below major_radius");
      ring.centre = ctx.vec(r["centre"], "ring.centre", true, b.table_height + ring.minor_radius);
      if (r["axis"]) {
        ring.axis = ctx.vec(r["axis"], "ring.axis", false, 0);
        if (ring.axis.norm() < 1e-9) ctx.fail(r["axis"], "ring.axis: must not be zero");
        // An axis of unit length to rounding is kept as written: normalising it again may move
        // it by an ulp, and format_board() would not read back bit for bit (found by fuzz_scenario).
        if (std::abs(ring.axis.norm() - 1.0) > 1e-12) ring.axis.normalize();
      }
      for (const auto& q : b.rings)
        if (q.colour == ring.colour) ctx.fail(r, std::string("ring: a second ") + colour_name(ring.colour) + " ring");
      b.rings.push_back(ring);
    }
  }
  if (const auto cam = root["camera"]) {
    ctx.keys(cam, "camera", {"width", "height", "fx", "fy", "cx", "cy", "eye", "target"});
    auto& c = b.camera;
    // Whole pixels, 1 .. 8192, checked before the cast (found by fuzz_board: a cast of 4.8e73 to int).
    if (cam["width"]) c.width = ctx.integer(cam["width"], "camera.width", 1, 8192);
    if (cam["height"]) c.height = ctx.integer(cam["height"], "camera.height", 1, 8192);
    // Intrinsics scale with resolution unless given.
    const double scale = c.width / 640.0;
    c.fx = c.fy = 615.0 * scale;
    c.cx = c.width / 2.0;
    c.cy = c.height / 2.0;
    if (cam["fx"]) c.fx = ctx.positive(cam["fx"], "camera.fx");
    if (cam["fy"]) c.fy = ctx.positive(cam["fy"], "camera.fy");
    if (cam["cx"]) c.cx = ctx.number(cam["cx"], "camera.cx");
    if (cam["cy"]) c.cy = ctx.number(cam["cy"], "camera.cy");
    if (cam["eye"] || cam["target"]) {
      if (!cam["eye"] || !cam["target"]) ctx.fail(cam, "camera: eye and target go together");
      const auto eye = ctx.vec(cam["eye"], "camera.eye", false, 0);
      const auto target = ctx.vec(cam["target"], "camera.target", false, 0);
      if ((target - eye).norm() < 1e-6) ctx.fail(cam, "camera: eye and target coincide");
      c.look(eye, target);
    } else {
      c.look(paper_board().camera.eye, paper_board().camera.target);
    }
  } else {
    b.camera.look(paper_board().camera.eye, paper_board().camera.target);
  }
  return b;
}

}  // namespace

Board parse_board(const std::string& yaml_text, const std::string& name) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    throw io::InputError(name, e.mark.line + 1, e.mark.column + 1, "YAML syntax: " + e.msg);
  }
  const Ctx ctx{name};
  if (!root.IsMap())  // an empty document has no mark: its top level is line 1
    throw io::InputError(name, root.Mark().line >= 0 ? root.Mark().line + 1 : 1, root.Mark().column >= 0 ? root.Mark().column + 1 : 1,
                         "expected a mapping at the top level");
  try {
    if (root["board"]) return parse_node(root["board"], ctx);
    return parse_node(root, ctx);
  } catch (const YAML::Exception& e) {  // e.g. a key that is not a scalar
    throw io::InputError(name, e.mark.line >= 0 ? e.mark.line + 1 : 0, e.mark.column >= 0 ? e.mark.column + 1 : 0,
                         "YAML: " + e.msg);
  }
}

Board load_board(const std::string& path) {
  return parse_board(io::read_input_file(path), path);
}

}  // namespace surgauto::scene

namespace surgauto::scene {

const Peg* peg_of_colour(const Board& board, Colour colour) noexcept {
  for (const auto& p : board.pegs)
    if (p.colour == colour) return &p;
  return nullptr;
}

bool ring_threaded_on(const Ring& r, const Peg& p) noexcept {
  const double d = std::hypot(r.centre.x() - p.base.x(), r.centre.y() - p.base.y());
  return d <= r.major_radius - r.minor_radius - p.radius && r.centre.z() < p.base.z() + p.height &&
         r.centre.z() > p.base.z() - r.major_radius;
}

bool ring_on_its_peg(const Ring& ring, const Board& board) noexcept {
  const int slot = ring.target ? *ring.target : slot_of_peg(board, colour_name(ring.colour));
  const Peg* p = peg_in_slot(board, slot);
  return p != nullptr && ring_threaded_on(ring, *p);
}

int pegs_of_colour(const Board& board, Colour colour) noexcept {
  int n = 0;
  for (const auto& p : board.pegs) n += p.colour == colour ? 1 : 0;
  return n;
}

std::vector<int> peg_slots(const Board& board) {
  std::vector<int> slot(board.pegs.size(), -1);
  std::array<bool, kMaxPegSlots> used{};
  for (std::size_t i = 0; i < board.pegs.size(); ++i)
    if (pegs_of_colour(board, board.pegs[i].colour) == 1) {
      slot[i] = static_cast<int>(board.pegs[i].colour);
      used[static_cast<std::size_t>(slot[i])] = true;
    }
  int next = 0;
  for (std::size_t i = 0; i < board.pegs.size(); ++i) {
    if (slot[i] >= 0) continue;
    while (next < kMaxPegSlots && used[static_cast<std::size_t>(next)]) ++next;
    if (next >= kMaxPegSlots) break;
    slot[i] = next;
    used[static_cast<std::size_t>(next)] = true;
  }
  return slot;
}

const Peg* peg_in_slot(const Board& board, int slot) noexcept {
  if (slot < 0) return nullptr;
  const std::vector<int> s = peg_slots(board);
  for (std::size_t i = 0; i < s.size(); ++i)
    if (s[i] == slot) return &board.pegs[i];
  return nullptr;
}

int slot_of_peg_name(const Board& board, const std::string& name) noexcept {
  if (name.empty()) return -1;
  const std::vector<int> s = peg_slots(board);
  for (std::size_t i = 0; i < s.size(); ++i)
    if (board.pegs[i].name == name) return s[i];
  return -1;
}

int slot_of_peg(const Board& board, const std::string& name_or_colour) noexcept {
  const int by_name = slot_of_peg_name(board, name_or_colour);
  if (by_name >= 0) return by_name;
  const auto c = colour_from_name(name_or_colour);
  if (!c) return -1;
  const int n = pegs_of_colour(board, *c);
  if (n == 1) return static_cast<int>(*c);
  if (n > 1) return -1;
  // No peg of that colour: on a board of one peg per colour the colour still names its slot.
  for (const auto& p : board.pegs)
    if (pegs_of_colour(board, p.colour) > 1) return -1;
  return static_cast<int>(*c);
}

std::string peg_label(const Board& board, int slot) {
  const Peg* p = peg_in_slot(board, slot);
  if (p && !p->name.empty()) return "peg " + p->name;
  if (p) return std::string("the ") + colour_name(p->colour) + " peg";
  if (slot >= 0 && slot < kColourCount) return std::string("the ") + colour_name(static_cast<Colour>(slot)) + " peg";
  return "peg slot " + std::to_string(slot);
}

}  // namespace surgauto::scene

#include "surgauto/io/number_format.hpp"

namespace surgauto::scene {

void CameraModel::look(const Eigen::Vector3d& from, const Eigen::Vector3d& at) {
  eye = from;
  target = at;
  base_from_camera = look_at(from, at);
}

namespace {

std::string num(double v) { return io::format_double(v); }
// What a ring's target slot is written as: the peg's name, else its colour.
std::string target_text(const Board& b, int slot) {
  const Peg* p = peg_in_slot(b, slot);
  if (p && !p->name.empty()) return p->name;
  if (p) return colour_name(p->colour);
  return slot >= 0 && slot < kColourCount ? colour_name(static_cast<Colour>(slot)) : std::to_string(slot);
}
std::string vec(const Eigen::Vector3d& v, int n = 3) {
  std::string s = std::string("[").append(num(v.x())).append(", ").append(num(v.y()));  // not "[" + ...: GCC 12 -Wrestrict false positive
  if (n == 3) s += ", " + num(v.z());
  return s + "]";
}

}  // namespace

std::string format_board(const Board& b) {
  std::string out = "board:\n";
  out += "  table_height: " + num(b.table_height) + "\n";
  out += "  workspace: {min: " + vec(b.workspace_min) + ", max: " + vec(b.workspace_max) + "}\n";
  out += "  pegs:\n";
  for (const auto& p : b.pegs)
    out += std::string("    - {colour: ") + colour_name(p.colour) + ", base: " + vec(p.base, p.base.z() == b.table_height ? 2 : 3) +
           ", radius: " + num(p.radius) + ", height: " + num(p.height) + (p.name.empty() ? std::string() : ", name: " + p.name) + "}\n";
  out += "  rings:\n";
  for (const auto& r : b.rings)
    out += std::string("    - {colour: ") + colour_name(r.colour) + ", centre: " + vec(r.centre) + ", axis: " + vec(r.axis) +
           ", major_radius: " + num(r.major_radius) + ", minor_radius: " + num(r.minor_radius) +
           (r.target ? std::string(", target: ") + target_text(b, *r.target) : std::string()) + "}\n";
  const CameraModel& c = b.camera;
  out += "  camera: {width: " + std::to_string(c.width) + ", height: " + std::to_string(c.height) + ", fx: " + num(c.fx) +
         ", fy: " + num(c.fy) + ", cx: " + num(c.cx) + ", cy: " + num(c.cy) + ", eye: " + vec(c.eye) + ", target: " + vec(c.target) +
         "}\n";
  return out;
}

}  // namespace surgauto::scene
