// File formats of the motion layer: demonstration CSV (errors name file, line, column), DMP JSON
// (exact round trip, strict schema), number formatting.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "surgauto/core/dmp_learning.hpp"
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
  expect_error([&] { io::parse_dmp(replace(good, "\"version\": 1", "\"version\": 2"), "g.json"); }, "g.json:", "unsupported version 2");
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

}  // namespace
