// File formats of the motion layer: demonstration CSV with or without the orientation (errors
// name file, line, column), trajectory CSV, DMP JSON versions 1 and 2 (exact round trip, strict
// schema), number formatting.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "surgauto/core/dmp_learning.hpp"
#include "surgauto/core/pose.hpp"
#include "surgauto/io/csv.hpp"
#include "surgauto/io/dmp_json.hpp"
#include "surgauto/io/input_error.hpp"
#include "surgauto/io/number_format.hpp"

using namespace surgauto;

namespace {

// Expects parse to throw InputError whose message starts with "name:line:col:" and contains what.
template <typename F>
void expect_error(F&& parse, const std::string& where, const std::string& what) {
  try {
    parse();
    FAIL() << "no error; expected " << where << " ... " << what;
  } catch (const io::InputError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind(where, 0), 0u) << msg;
    EXPECT_NE(msg.find(what), std::string::npos) << msg;
  }
}

TEST(NumberFormat, RoundTripsEveryDoubleExactly) {
  const double values[] = {0.0, -0.0, 1.0, 0.1, 1.0 / 3.0, 6.02214076e23, 5e-324, std::numeric_limits<double>::max(),
                           -2.2250738585072014e-308, 0.30000000000000004};
  for (double v : values) {
    double back = 0;
    ASSERT_TRUE(io::parse_double(io::format_double(v), back)) << io::format_double(v);
    EXPECT_EQ(std::memcmp(&v, &back, sizeof v), 0) << io::format_double(v);
  }
  EXPECT_EQ(io::format_double(0.1), "0.1");  // shortest form
  double x;
  EXPECT_FALSE(io::parse_double("1.5x", x));
  EXPECT_FALSE(io::parse_double("", x));
  EXPECT_TRUE(io::parse_double(" +2.5 ", x));
  EXPECT_EQ(x, 2.5);
}

TEST(DemonstrationCsv, ParsesCommentsHeaderAndRows) {
  const auto d = io::parse_demonstration("# a comment\nt,x,y,z\n0,1,2,3\n\n0.5, 1.5,2.5 ,3.5\r\n", "demo.csv");
  ASSERT_EQ(d.samples(), 2);
  EXPECT_EQ(d.t[1], 0.5);
  EXPECT_EQ(d.x[5], 3.5);
}

TEST(DemonstrationCsv, ErrorsNameFileLineAndColumn) {
  expect_error([] { io::parse_demonstration("t,x,y\n0,1,2\n", "a.csv"); }, "a.csv:1:1:", "header");
  expect_error([] { io::parse_demonstration("t,x,why,z\n", "a.csv"); }, "a.csv:1:5:", "'y'");
  expect_error([] { io::parse_demonstration("t,x,y,z\n0,1,2,3\n0.1,1,abc,3\n", "b.csv"); }, "b.csv:3:7:", "not a number");
  expect_error([] { io::parse_demonstration("t,x,y,z\n0,1,2,3\n0.1,1,2\n", "b.csv"); }, "b.csv:3:1:", "expected 4 fields");
  expect_error([] { io::parse_demonstration("t,x,y,z\n0,1,2,3\n0.1,nan,2,3\n", "c.csv"); }, "c.csv:3:5:", "finite");
  expect_error([] { io::parse_demonstration("t,x,y,z\n0,1,2,3\n0.1,inf,2,3\n", "c.csv"); }, "c.csv:3:5:", "finite");
  expect_error([] { io::parse_demonstration("t,x,y,z\n0,1,2,3\n0,1,2,3\n", "d.csv"); }, "d.csv:3:1:", "increase strictly");
  expect_error([] { io::parse_demonstration("t,x,y,z\n0.2,1,2,3\n0.1,1,2,3\n", "d.csv"); }, "d.csv:3:1:", "increase strictly");
  expect_error([] { io::parse_demonstration("t,x,y,z\n0,1,2,3\n", "e.csv"); }, "e.csv:2:", "at least two samples");
  expect_error([] { io::parse_demonstration("", "f.csv"); }, "f.csv:", "empty file");
  expect_error([] { io::read_demonstration("/nonexistent/dir/x.csv"); }, "/nonexistent/dir/x.csv:", "cannot open");
}

io::DmpFile learned_file() {
  io::DmpFile f;
  f.gesture = "CarryAndLeave";
  core::DmpParams p;
  p.basis_count = 30;
  EXPECT_EQ(f.model.configure(p), core::Status::kOk);
  std::vector<double> t, x;
  for (int k = 0; k <= 200; ++k) {
    const double u = k / 200.0;
    t.push_back(2.0 * u);
    x.insert(x.end(), {0.4 + 0.2 * u, 0.1 - 0.2 * u * u, 0.01 + 0.1 * std::sin(3.14159 * u)});
  }
  const core::DemonstrationView v{t.data(), x.data(), static_cast<int>(t.size())};
  core::LearnReport rep;
  EXPECT_EQ(core::learn(f.model, {&v, 1}, &rep), core::Status::kOk);
  f.fit_rms = rep.fit_rms;
  return f;
}

TEST(DmpJson, RoundTripIsBitExact) {
  const io::DmpFile f = learned_file();
  const std::string text = io::format_dmp(f);
  const io::DmpFile g = io::parse_dmp(text, "x.dmp.json");
  EXPECT_EQ(g.gesture, f.gesture);
  EXPECT_EQ(g.model.params.basis_count, 30);
  EXPECT_EQ(std::memcmp(g.model.weights.data(), f.model.weights.data(), sizeof(double) * f.model.weights.size()), 0);
  EXPECT_EQ(g.model.reference_direction, f.model.reference_direction);
  EXPECT_EQ(g.model.mean_duration, f.model.mean_duration);
  EXPECT_EQ(io::format_dmp(g), text);  // encode-decode-encode is the identity
  for (int i = 0; i < 30; ++i) EXPECT_EQ(g.model.basis.centre(i), f.model.basis.centre(i));
}

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto p = s.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  if (p != std::string::npos) s.replace(p, from.size(), to);
  return s;
}

TEST(DmpJson, RejectsUnknownKeysWrongVersionAndBadValues) {
  const std::string good = io::format_dmp(learned_file());
  expect_error([&] { io::parse_dmp(replace(good, "\"alpha\"", "\"alhpa\""), "g.json"); }, "g.json:", "unknown key 'alhpa'");
  expect_error([&] { io::parse_dmp(replace(good, "\"version\": 2", "\"version\": 3"), "g.json"); }, "g.json:", "unsupported version 3");
  expect_error([&] { io::parse_dmp(replace(good, "\"version\": 2", "\"version\": 4294967297"), "g.json"); }, "g.json:",
               "unsupported version 4294967297");
  expect_error([&] { io::parse_dmp(replace(good, "\"basis_count\": 30", "\"basis_count\": 101"), "g.json"); }, "g.json:",
               "exceeds the capacity of 100");
  expect_error([&] { io::parse_dmp(replace(good, "\"basis_count\": 30", "\"basis_count\": 29"), "g.json"); }, "g.json:",
               "'weights' must be an array of basis_count (29) rows");
  expect_error([&] { io::parse_dmp(replace(good, "\"tolerance\": 0.05", "\"tolerance\": -1"), "g.json"); }, "g.json:",
               "parameters rejected");
  expect_error([&] { io::parse_dmp(replace(good, "\"alpha\": 3.0", "\"alpha\": \"3\""), "g.json"); }, "g.json:", "'alpha' must be a number");
  expect_error([&] { io::parse_dmp(good.substr(0, good.size() / 2), "g.json"); }, "g.json:", "not valid JSON");
  expect_error([&] { io::parse_dmp("[1,2]", "g.json"); }, "g.json:", "expected a JSON object");
  expect_error([&] { io::parse_dmp(replace(good, "\"format\": \"surgauto.dmp\"", "\"format\": \"other\""), "g.json"); }, "g.json:",
               "'format'");
  // A number beyond a double is nlohmann's out_of_range, not a parse_error: still an InputError,
  // placed on the line of the number (found by fuzz_dmp).
  expect_error([&] { io::parse_dmp(replace(good, "\"alpha\": 3.0", "\"alpha\": 1e999"), "g.json"); }, "g.json:2:",
               "number overflow parsing '1e999'");
}

// --- Orientation (DMP format version 2, demonstration and trajectory CSV with a quaternion) ---

// A demonstration with a wrist motion: a turn of 40 degrees about z and a 6 degree tilt bump.
io::Demonstration wrist_demo() {
  io::Demonstration d;
  d.source = "wrist.csv";
  for (int k = 0; k <= 200; ++k) {
    const double u = k / 200.0, mj = u * u * u * (10 - 15 * u + 6 * u * u);
    d.t.push_back(2.0 * u);
    d.x.insert(d.x.end(), {0.4 + 0.2 * u, 0.1 - 0.2 * u * u, 0.01 + 0.1 * std::sin(3.14159 * u)});
    const core::Quat q = core::quaternion_exp(core::Vec3(0.0, 1.0, 0.0) * (0.105 * 16 * u * u * (1 - u) * (1 - u))) *
                         core::tool_down(0.3 + 0.7 * mj);
    d.q.insert(d.q.end(), {q.w(), q.x(), q.y(), q.z()});
  }
  return d;
}

// text with what follows `prefix` up to the next `stop` (the first array element, or with ']' the
// first row) replaced by `element`.
std::string with_first_element(std::string text, const std::string& prefix, const std::string& element, char stop = ',') {
  const std::size_t at = text.find(prefix);
  EXPECT_NE(at, std::string::npos) << prefix;
  if (at == std::string::npos) return text;
  const std::size_t from = at + prefix.size(), to = text.find(stop, from);
  return text.replace(from, to - from, element);
}

io::DmpFile learned_file_with_orientation() {
  io::DmpFile f;
  f.gesture = "MoveAndGrasp";
  core::DmpParams p;
  p.basis_count = 30;
  EXPECT_EQ(f.model.configure(p), core::Status::kOk);
  const io::Demonstration d = wrist_demo();
  const core::DemonstrationView v = d.view();
  core::LearnReport rep;
  EXPECT_EQ(core::learn(f.model, {&v, 1}, &rep), core::Status::kOk);
  EXPECT_TRUE(f.model.has_orientation);
  f.fit_rms = rep.fit_rms;
  f.orientation_fit_rms = rep.orientation_fit_rms;
  return f;
}

TEST(DemonstrationCsv, OrientationColumnsRoundTripExactly) {
  const io::Demonstration d = wrist_demo();
  const std::string text = io::format_demonstration(d, {"a comment"});
  EXPECT_EQ(text.rfind("# a comment\nt,x,y,z,qw,qx,qy,qz\n", 0), 0u) << text.substr(0, 80);
  const io::Demonstration back = io::parse_demonstration(text, "w.csv");
  EXPECT_EQ(back.t, d.t);
  EXPECT_EQ(back.x, d.x);
  EXPECT_EQ(back.q, d.q);  // bit for bit: shortest round-trip numbers
  EXPECT_TRUE(back.has_orientation());
  EXPECT_EQ(back.view().q, back.q.data());
  EXPECT_EQ(io::format_demonstration(back, {"a comment"}), text);
  // Without the columns: no orientation, a null view, the old header.
  const auto plain = io::parse_demonstration("t,x,y,z\n0,1,2,3\n1,2,3,4\n", "p.csv");
  EXPECT_FALSE(plain.has_orientation());
  EXPECT_EQ(plain.view().q, nullptr);
  EXPECT_EQ(io::format_demonstration(plain), "t,x,y,z\n0,1,2,3\n1,2,3,4\n");
  // Any non-zero quaternion is taken as written (the learner normalises it); spaces and CRLF too.
  const auto scaled = io::parse_demonstration("t,x,y,z,qw,qx,qy,qz\r\n0,1,2,3, 2,0,0,0\r\n1,2,3,4,0,-1e-3,0,0\r\n", "s.csv");
  ASSERT_EQ(scaled.q.size(), 8u);
  EXPECT_EQ(scaled.q[0], 2.0);
  EXPECT_EQ(scaled.q[5], -1e-3);
}

TEST(DemonstrationCsv, OrientationErrorsNameFileLineAndColumn) {
  const std::string h = "t,x,y,z,qw,qx,qy,qz\n";
  expect_error([] { io::parse_demonstration("t,x,y,z,qw,qx,qy\n", "a.csv"); }, "a.csv:1:1:", "'t,x,y,z,qw,qx,qy,qz' (7 columns found)");
  expect_error([] { io::parse_demonstration("t,x,y,z,qw,qx,qy,qq\n", "a.csv"); }, "a.csv:1:18:", "expected header column 'qz', found 'qq'");
  expect_error([] { io::parse_demonstration("t,x,y,z,qx,qw,qy,qz\n", "a.csv"); }, "a.csv:1:9:", "expected header column 'qw'");
  expect_error([&] { io::parse_demonstration(h + "0,1,2,3,1,0,0,0\n0.1,1,2,3\n", "b.csv"); }, "b.csv:3:1:",
               "expected 8 fields (t,x,y,z,qw,qx,qy,qz), found 4");
  expect_error([] { io::parse_demonstration("t,x,y,z\n0,1,2,3\n0.1,1,2,3,1,0,0,0\n", "b.csv"); }, "b.csv:3:1:",
               "expected 4 fields (t,x,y,z), found 8");
  expect_error([&] { io::parse_demonstration(h + "0,1,2,3,1,0,0,0\n0.1,1,2,3,1,nan,0,0\n", "c.csv"); }, "c.csv:3:13:",
               "column 'qx': value must be finite");
  expect_error([&] { io::parse_demonstration(h + "0,1,2,3,1,0,0,inf\n", "c.csv"); }, "c.csv:2:15:", "column 'qz': value must be finite");
  expect_error([&] { io::parse_demonstration(h + "0,1,2,3,1,0,0,0\n0.1,1,2,3,1,0,x,0\n", "c.csv"); }, "c.csv:3:15:",
               "column 'qy': 'x' is not a number");
  expect_error([&] { io::parse_demonstration(h + "0,1,2,3,1,0,0,0\n0.1,1,2,3,0,0,0,0\n", "z.csv"); }, "z.csv:3:11:",
               "the quaternion (qw,qx,qy,qz) has norm 0, below 1e-06");
  // Finite components whose norm overflows (a libFuzzer find): no orientation either.
  expect_error([&] { io::parse_demonstration(h + "0,1,2,3,1,0,0,0\n0.1,1,2,3,-3.4e306,0,0,0\n", "o.csv"); }, "o.csv:3:11:",
               "too large to normalise");
  expect_error([&] { io::parse_demonstration(h + "0,1,2,3,1e-7,0,0,-1e-7\n0.1,1,2,3,1,0,0,0\n", "z.csv"); }, "z.csv:2:9:",
               "has norm 1.414213562373095e-07");
  // The checks of the position-only file still apply with the orientation.
  expect_error([&] { io::parse_demonstration(h + "0,1,2,3,1,0,0,0\n0,1,2,3,1,0,0,0\n", "d.csv"); }, "d.csv:3:1:", "increase strictly");
  expect_error([&] { io::parse_demonstration(h + "0,1,2,3,1,0,0,0\n", "e.csv"); }, "e.csv:2:", "at least two samples");
}

TEST(TrajectoryCsv, HeaderWithAndWithoutOrientation) {
  std::vector<io::TrajectorySample> s{{0.0, core::Vec3(1, 2, 3), core::Vec3(0.5, 0, -0.25)}};
  EXPECT_EQ(io::format_trajectory(s), "t,x,y,z,vx,vy,vz\n0,1,2,3,0.5,0,-0.25\n");
  s[0].has_orientation = true;
  s[0].q = core::Quat(0.5, -0.5, 0.5, 0.5);
  s[0].w = core::Vec3(0.1, 0, -2);
  EXPECT_EQ(io::format_trajectory(s), "t,x,y,z,vx,vy,vz,qw,qx,qy,qz,wx,wy,wz\n0,1,2,3,0.5,0,-0.25,0.5,-0.5,0.5,0.5,0.1,0,-2\n");
  s.push_back({0.01, core::Vec3(1, 2, 3), core::Vec3::Zero()});  // no orientation: not one file's samples
  EXPECT_THROW(io::format_trajectory(s), std::invalid_argument);
  EXPECT_EQ(io::format_trajectory({}), "t,x,y,z,vx,vy,vz\n");
}

TEST(DmpJson, Version2WithOrientationRoundTripsBitForBit) {
  const io::DmpFile f = learned_file_with_orientation();
  const std::string text = io::format_dmp(f);
  EXPECT_NE(text.find("\"version\": 2"), std::string::npos);
  EXPECT_NE(text.find("\"orientation\": {"), std::string::npos);
  const io::DmpFile g = io::parse_dmp(text, "o.dmp.json");
  ASSERT_TRUE(g.model.has_orientation);
  const auto same = [](const auto& a, const auto& b) { return std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0; };
  EXPECT_TRUE(same(g.model.orientation_weights, f.model.orientation_weights));
  EXPECT_TRUE(same(g.model.weights, f.model.weights));
  EXPECT_TRUE(same(g.model.mean_start_orientation.coeffs(), f.model.mean_start_orientation.coeffs()));
  EXPECT_TRUE(same(g.model.mean_goal_orientation.coeffs(), f.model.mean_goal_orientation.coeffs()));
  EXPECT_EQ(g.orientation_fit_rms, f.orientation_fit_rms);
  EXPECT_GT(g.orientation_fit_rms, 0.0);
  EXPECT_EQ(g.model.params.goal_alpha, f.model.params.goal_alpha);
  EXPECT_EQ(io::format_dmp(g), text);
  // Other orientation parameters survive the trip too.
  io::DmpFile h = f;
  h.model.params.orientation_stiffness = 400.5;
  h.model.params.orientation_tolerance = 0.02;
  h.model.params.orientation_floor = 0.001;
  h.model.params.goal_alpha = 0.0;
  const io::DmpFile k = io::parse_dmp(io::format_dmp(h), "h.dmp.json");
  EXPECT_EQ(k.model.params.orientation_stiffness, 400.5);
  EXPECT_EQ(k.model.params.orientation_tolerance, 0.02);
  EXPECT_EQ(k.model.params.orientation_floor, 0.001);
  EXPECT_EQ(k.model.params.goal_alpha, 0.0);
  // Without an orientation part: no "orientation" object, but the parameters are written.
  const std::string plain = io::format_dmp(learned_file());
  EXPECT_EQ(plain.find("\"orientation\""), std::string::npos);
  EXPECT_NE(plain.find("\"goal_alpha\": 10.0"), std::string::npos);
  EXPECT_FALSE(io::parse_dmp(plain, "p.dmp.json").model.has_orientation);
}

TEST(DmpJson, Version1FilesStillRead) {
  // fixtures/fuzz/dmp/minimal.dmp.json, a version 1 file.
  const std::string v1 =
      "{\"format\": \"surgauto.dmp\", \"version\": 1, \"gesture\": \"Test\", \"alpha\": 3, \"stiffness\": [100, 100, 100], "
      "\"tolerance\": 0.05, \"basis_count\": 2, \"invariance\": \"none\", \"reference_direction\": [1, 0, 0], "
      "\"mean_start\": [0, 0, 0], \"mean_goal\": [0.1, 0, 0], \"mean_duration\": 1, \"demo_count\": 1, \"fit_rms\": 0, "
      "\"weights\": [[0, 0, 0], [1, -1, 0.5]]}";
  const io::DmpFile f = io::parse_dmp(v1, "v1.dmp.json");
  EXPECT_FALSE(f.model.has_orientation);
  EXPECT_EQ(f.model.weights(1, 1), -1.0);
  const core::DmpParams defaults;
  EXPECT_EQ(f.model.params.orientation_stiffness, defaults.orientation_stiffness);
  EXPECT_EQ(f.model.params.orientation_tolerance, defaults.orientation_tolerance);
  EXPECT_EQ(f.model.params.orientation_floor, defaults.orientation_floor);
  EXPECT_EQ(f.model.params.goal_alpha, defaults.goal_alpha);
  // It is written back as version 2, which reads to the same model.
  const std::string v2 = io::format_dmp(f);
  EXPECT_NE(v2.find("\"version\": 2"), std::string::npos);
  EXPECT_EQ(io::format_dmp(io::parse_dmp(v2, "v2.dmp.json")), v2);
  // Version 1 has no orientation keys.
  expect_error([&] { io::parse_dmp(replace(v1, "\"alpha\": 3,", "\"alpha\": 3, \"goal_alpha\": 5,"), "v1.json"); }, "v1.json:",
               "unknown key 'goal_alpha' (a version 2 key in a version 1 file)");
  // In version 2 the orientation parameters may be left out (defaults).
  const io::DmpFile g = io::parse_dmp(replace(v1, "\"version\": 1", "\"version\": 2"), "v2.json");
  EXPECT_EQ(g.model.params.goal_alpha, defaults.goal_alpha);
}

TEST(DmpJson, RejectsBadOrientationParts) {
  const io::DmpFile f = learned_file_with_orientation();
  const std::string good = io::format_dmp(f);
  // Keys are sorted: the orientation object (indented one level: its arrays' elements by three
  // spaces) comes before "orientation_floor" ... "weights", so its "weights" is the first one.
  const std::string o_weights = "\"weights\": [\n   [";
  ASSERT_LT(good.find(o_weights), good.find("\"orientation_floor\""));
  expect_error([&] { io::parse_dmp(replace(good, o_weights, "\"weights\": [\n   [1, 2, 3],\n   ["), "g.json"); }, "g.json:",
               "'orientation.weights' must be an array of basis_count (30) rows");
  expect_error([&] { io::parse_dmp(with_first_element(good, o_weights, "1, 2", ']'), "g.json"); }, "g.json:",
               "'orientation.weights[0]' must be an array of 3 numbers");
  expect_error([&] { io::parse_dmp(replace(good, o_weights, "\"weights\": [\n   [1, 1e999, 3],\n   ["), "g.json"); }, "g.json:",
               "number overflow");
  expect_error([&] { io::parse_dmp(with_first_element(good, o_weights, "1, \"2\", 3", ']'), "g.json"); }, "g.json:",
               "'orientation.weights[0]' must be a number");
  expect_error([&] { io::parse_dmp(replace(good, "\"orientation\": {", "\"orientation\": {\n  \"extra\": 1,"), "g.json"); }, "g.json:",
               "unknown key 'orientation.extra'");
  expect_error([&] { io::parse_dmp(replace(good, "\"orientation\": {", "\"orientation\": 1, \"unused\": {"), "g.json"); }, "g.json:",
               "unknown key 'unused'");
  // Quaternions: four finite numbers, not zero.
  io::DmpFile zero = f;
  zero.model.mean_goal_orientation = core::Quat(0, 0, 0, 0);
  expect_error([&] { io::parse_dmp(io::format_dmp(zero), "g.json"); }, "g.json:", "'orientation.mean_goal' is a zero quaternion");
  zero.model.mean_goal_orientation = f.model.mean_goal_orientation;
  zero.model.mean_start_orientation = core::Quat(1e-7, 0, 0, 0);
  expect_error([&] { io::parse_dmp(io::format_dmp(zero), "g.json"); }, "g.json:", "'orientation.mean_start' is a zero quaternion");
  const std::string o_start = "\"mean_start\": [\n   ";  // three spaces: the orientation's
  ASSERT_NE(good.find(o_start), std::string::npos);
  expect_error([&] { io::parse_dmp(with_first_element(good, o_start, "\"w\""), "g.json"); }, "g.json:",
               "'orientation.mean_start' must be a number");
  expect_error([&] { io::parse_dmp(with_first_element(good, o_start, "1, 2"), "g.json"); }, "g.json:",
               "'orientation.mean_start' must be an array of 4 numbers (w, x, y, z)");
  // A missing part of the orientation object; its fit_rms alone may be left out.
  const std::size_t at = good.find(o_start), end = good.find("],\n", at) + 3;
  std::string missing = good;
  missing.erase(at, end - at);
  expect_error([&] { io::parse_dmp(missing, "g.json"); }, "g.json:", "missing key 'orientation.mean_start'");
  const std::string o_fit = "\"fit_rms\": " + io::format_double(f.orientation_fit_rms) + ",\n";
  ASSERT_NE(good.find(o_fit), std::string::npos);
  EXPECT_EQ(io::parse_dmp(replace(good, o_fit, ""), "g.json").orientation_fit_rms, 0.0);
  // The orientation parameters.
  expect_error([&] { io::parse_dmp(replace(good, "\"orientation_stiffness\": 1050.0", "\"orientation_stiffness\": -1.0"), "g.json"); },
               "g.json:", "parameters rejected");
  expect_error([&] { io::parse_dmp(replace(good, "\"orientation_tolerance\": 0.05", "\"orientation_tolerance\": 1.0"), "g.json"); },
               "g.json:", "0 < orientation_tolerance < 1");
  expect_error([&] { io::parse_dmp(replace(good, "\"goal_alpha\": 10.0", "\"goal_alpha\": -0.5"), "g.json"); }, "g.json:",
               "goal_alpha >= 0");
  expect_error([&] { io::parse_dmp(replace(good, "\"goal_alpha\": 10.0", "\"goal_alpha\": null"), "g.json"); }, "g.json:",
               "'goal_alpha' must be a number");
  expect_error([&] { io::parse_dmp(replace(good, "\"orientation_floor\": 0.01", "\"orientation_floor\": 1e999"), "g.json"); },
               "g.json:", "number overflow");
}

}  // namespace
