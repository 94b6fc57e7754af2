// Frame files: PCD (ascii, binary) + PNG + camera.json round trips, and clear errors on bad files.
#include <charconv>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>

#include <gtest/gtest.h>

#include "surgauto/camera/frame_io.hpp"
#include "surgauto/camera/render.hpp"
#include "surgauto/io/input_error.hpp"

using namespace surgauto;
using namespace surgauto::camera;
namespace fs = std::filesystem;

namespace {

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::path(SURGAUTO_BINARY_DIR) / "test_camera_frame_io" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

void write_all(const fs::path& p, const std::string& s) {
  std::ofstream out(p, std::ios::binary);
  out << s;
}

Frame small_frame() {
  SimScene sim;
  sim.board = scene::paper_board();
  sim.board.camera.width = 160;
  sim.board.camera.height = 120;
  sim.board.camera.fx = sim.board.camera.fy = 153.75;
  sim.board.camera.cx = 80;
  sim.board.camera.cy = 60;
  RenderOptions opt;
  opt.missing_fraction = 0.05;
  opt.time_ns = 4321;
  return render(sim, opt);
}

bool same_floats(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

// Expects fn to throw InputError whose message contains every part.
template <typename Fn>
void expect_input_error(Fn fn, std::initializer_list<std::string> parts) {
  try {
    fn();
    ADD_FAILURE() << "no error";
  } catch (const io::InputError& e) {
    for (const auto& p : parts) EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
  }
}

const char* kHeader =
    "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z rgb\nSIZE 4 4 4 4\nTYPE F F F U\nCOUNT 1 1 1 1\nWIDTH 2\nHEIGHT 1\n"
    "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\n";

}  // namespace

TEST(CameraFrameIo, BinaryAndAsciiRoundTripBitForBit) {
  const Frame f = small_frame();
  for (const auto enc : {PcdEncoding::kBinary, PcdEncoding::kAscii}) {
    const fs::path d = temp_dir(enc == PcdEncoding::kBinary ? "binary" : "ascii");
    write_frame(d.string(), f, enc);
    const Frame g = read_frame(d.string());
    EXPECT_TRUE(same_floats(f.xyz, g.xyz));  // NaN pixels included
    EXPECT_EQ(f.rgb, g.rgb);
    EXPECT_EQ(g.time_ns, 4321);
    EXPECT_EQ(g.camera.width, 160);
    EXPECT_EQ(g.camera.fx, f.camera.fx);
    EXPECT_TRUE(g.camera.base_from_camera.matrix() == f.camera.base_from_camera.matrix());
    // And the cloud's own rgb field matches the PNG.
    EXPECT_EQ(read_pcd((d / "cloud.pcd").string()).rgb, f.rgb);
  }
}

TEST(CameraFrameIo, ReadsPclStyleAsciiWithFloatPackedRgbAndExtraFields) {
  // PCL writes PointXYZRGB's rgb as TYPE F holding the packed bits; extra fields are skipped.
  const uint32_t red = 0x00FF0000u;
  float f;
  std::memcpy(&f, &red, 4);
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, f);
  const std::string rgb_text(buf, r.ptr);
  const std::string text = "VERSION .7\nFIELDS normal_x x y z rgb\nSIZE 4 4 4 4 4\nTYPE F F F F F\nCOUNT 1 1 1 1 1\n"
                           "WIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\n"
                           "9 0.1 0.2 0.3 " + rgb_text + "\n9 nan nan nan " + rgb_text + "\n";
  const PcdCloud c = parse_pcd(text, "pcl.pcd");
  ASSERT_EQ(c.xyz.size(), 6u);
  EXPECT_EQ(c.xyz[0], 0.1f);
  EXPECT_EQ(c.xyz[2], 0.3f);
  EXPECT_TRUE(std::isnan(c.xyz[3]));
  EXPECT_EQ(c.rgb[0], 255);
  EXPECT_EQ(c.rgb[1], 0);
  EXPECT_EQ(c.rgb[2], 0);
}

TEST(CameraFrameIo, DoubleCoordinatesAccepted) {
  std::string text = "FIELDS x y z\nSIZE 8 8 8\nTYPE F F F\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA binary\n";
  const double v[3] = {1.5, -2.25, 0.125};
  text.append(reinterpret_cast<const char*>(v), sizeof v);
  const PcdCloud c = parse_pcd(text, "d.pcd");
  EXPECT_EQ(c.xyz[1], -2.25f);
  EXPECT_TRUE(c.rgb.empty());
}

TEST(CameraFrameIo, TruncatedBinary) {
  const Frame f = small_frame();
  const fs::path d = temp_dir("trunc_bin");
  write_frame(d.string(), f, PcdEncoding::kBinary);
  const std::string bytes = read_all(d / "cloud.pcd");
  write_all(d / "cloud.pcd", bytes.substr(0, bytes.size() - 7));
  expect_input_error([&] { read_frame(d.string()); }, {"cloud.pcd", "truncated binary PCD", "307200 bytes"});
}

TEST(CameraFrameIo, TruncatedAscii) {
  const std::string text = std::string(kHeader) + "DATA ascii\n0.1 0.2 0.3 255\n";
  expect_input_error([&] { parse_pcd(text, "a.pcd"); }, {"a.pcd:13", "truncated ascii PCD", "ends after 1"});
  const std::string short_line = std::string(kHeader) + "DATA ascii\n0.1 0.2 0.3 255\n0.1 0.2\n";
  expect_input_error([&] { parse_pcd(short_line, "b.pcd"); }, {"b.pcd:13:1", "expected 4 values, got 2"});
  const std::string junk = std::string(kHeader) + "DATA ascii\n0.1 0.2 0.3 255\n0.1 zz 0.3 7\n";
  expect_input_error([&] { parse_pcd(junk, "c.pcd"); }, {"c.pcd:13", "'zz' is not a number"});
}

TEST(CameraFrameIo, WrongFieldLayouts) {
  expect_input_error([] { parse_pcd("FIELDS x y\nSIZE 4 4\nTYPE F F\nWIDTH 1\nHEIGHT 1\nDATA ascii\n1 2\n", "n.pcd"); },
                     {"n.pcd", "must include x, y and z"});
  expect_input_error([] { parse_pcd("FIELDS x y z\nSIZE 4 4 4\nTYPE U F F\nWIDTH 1\nHEIGHT 1\nDATA ascii\n1 2 3\n", "t.pcd"); },
                     {"t.pcd", "field 'x' must be TYPE F"});
  expect_input_error([] { parse_pcd("FIELDS x y z\nSIZE 4 4\n", "s.pcd"); }, {"s.pcd:2:1", "SIZE: expected 3 entries"});
  expect_input_error([] { parse_pcd("FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 3\nHEIGHT 2\nPOINTS 5\nDATA binary\n", "p.pcd"); },
                     {"p.pcd", "POINTS 5 != WIDTH*HEIGHT 6"});
  expect_input_error([] { parse_pcd(std::string(kHeader) + "DATA binary_compressed\n", "c.pcd"); },
                     {"c.pcd:11", "binary_compressed is not supported"});
  expect_input_error([] { parse_pcd("FIELDS x y z\nCOLOUR red\n", "k.pcd"); }, {"k.pcd:2", "unknown PCD header line"});
  expect_input_error([] { parse_pcd("FIELDS x y z\n", "h.pcd"); }, {"h.pcd", "ends before its DATA line"});
  expect_input_error([] { parse_pcd("FIELDS x y z rgb\nSIZE 4 4 4 2\nTYPE F F F U\nWIDTH 1\nHEIGHT 1\nDATA ascii\n", "r.pcd"); },
                     {"r.pcd", "'rgb' must be 4 bytes"});
}

TEST(CameraFrameIo, PngOfAnotherSize) {
  const Frame f = small_frame();
  const fs::path d = temp_dir("png_size");
  write_frame(d.string(), f);
  write_png((d / "colour.png").string(), 80, 60, std::vector<uint8_t>(80 * 60 * 3, 100));
  expect_input_error([&] { read_frame(d.string()); }, {"colour.png", "image is 80x60 but the cloud is 160x120"});
  write_all(d / "colour.png", "not a png");
  expect_input_error([&] { read_frame(d.string()); }, {"colour.png", "not a readable"});
}

TEST(CameraFrameIo, BadCameraJson) {
  const Frame f = small_frame();
  const fs::path d = temp_dir("camera_json");
  write_frame(d.string(), f);
  const std::string good = read_all(d / "camera.json");
  auto with = [&](const std::string& from, const std::string& to) {
    std::string s = good;
    const auto pos = s.find(from);
    EXPECT_NE(pos, std::string::npos) << from;
    s.replace(pos, from.size(), to);
    write_all(d / "camera.json", s);
  };
  with("\"fx\": 153.75", "\"fx\": NaN");
  expect_input_error([&] { read_frame(d.string()); }, {"camera.json:4", "JSON syntax"});
  with("\"fx\": 153.75", "\"fx\": null");
  expect_input_error([&] { read_frame(d.string()); }, {"camera.json", "fx: expected a number"});
  with("\"fx\": 153.75", "\"fx\": -1");
  expect_input_error([&] { read_frame(d.string()); }, {"camera.json", "fx and fy must be > 0"});
  with("\"fx\": 153.75", "\"fx\": 1e999");  // overflows a double
  expect_input_error([&] { read_frame(d.string()); }, {"camera.json"});
  with("\"width\": 160", "\"width\": 161");
  expect_input_error([&] { read_frame(d.string()); }, {"cloud.pcd", "cloud is 160x120 but camera.json says 161x120"});
  with("\"base_from_camera\": [[", "\"base_from_camera\": [[2, ");
  expect_input_error([&] { read_frame(d.string()); }, {"camera.json"});
  std::string no_rot = good;
  write_all(d / "camera.json", "{\"width\": 160, \"height\": 120, \"fx\": 1, \"fy\": 1, \"cx\": 0, \"cy\": 0, "
                               "\"base_from_camera\": [[2,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}");
  expect_input_error([&] { read_frame(d.string()); }, {"camera.json", "not a rotation"});
  write_all(d / "camera.json", "{\"width\": 160, \"height\": 120, \"fx\": 1, \"fy\": 1, \"cx\": 0, \"cy\": 0, \"lens\": 3}");
  expect_input_error([&] { read_frame(d.string()); }, {"camera.json", "unknown key 'lens'"});
  expect_input_error([&] { read_frame((d / "nope").string()); }, {"nope", "not a frame directory"});
}

TEST(CameraFrameIo, MutatedFilesGiveInputErrorsNeverCrashes) {
  // Seeded random corruption of a valid binary and ascii PCD and camera.json: each either parses
  // or throws io::InputError; nothing else escapes (run under the sanitizers in CI).
  PcdCloud small;
  small.width = 4;
  small.height = 3;
  for (int i = 0; i < 12; ++i) {
    small.xyz.insert(small.xyz.end(), {0.01f * i, -0.02f * i, i % 5 ? 0.5f + i : std::nanf("")});
    small.rgb.insert(small.rgb.end(), {static_cast<uint8_t>(20 * i), 7, 200});
  }
  const fs::path d = temp_dir("mutate");
  write_pcd((d / "b.pcd").string(), small, PcdEncoding::kBinary);
  write_pcd((d / "a.pcd").string(), small, PcdEncoding::kAscii);
  const std::string inputs[2] = {read_all(d / "b.pcd"), read_all(d / "a.pcd")};
  scene::CameraModel cam = scene::paper_board().camera;
  const std::string json = camera_json(cam, 5);
  std::mt19937_64 gen(2024);
  const char alphabet[] = "0123456789 .-+eE\nnanFUIxyzrgbDATAWIDTH#{}[],\":";
  int parsed = 0, refused = 0;
  for (int iter = 0; iter < 3000; ++iter) {
    const std::string& base = iter % 3 == 2 ? json : inputs[iter % 2];
    std::string s = base;
    const int edits = 1 + static_cast<int>(gen() % 4);
    for (int e = 0; e < edits; ++e) {
      const std::size_t at = gen() % s.size();
      switch (gen() % 4) {
        case 0: s[at] = alphabet[gen() % (sizeof alphabet - 1)]; break;       // replace
        case 1: s.erase(at, 1 + gen() % 8); break;                            // delete
        case 2: s.insert(s.begin() + static_cast<std::ptrdiff_t>(at), alphabet[gen() % (sizeof alphabet - 1)]); break;
        default: s.resize(at); break;                                         // truncate
      }
      if (s.empty()) s.push_back(' ');
    }
    try {
      if (&base == &json) {
        scene::CameraModel c;
        int64_t t = 0;
        parse_camera_json(s, "m.json", c, t);
        EXPECT_TRUE(c.base_from_camera.matrix().allFinite() && c.fx > 0);
      } else {
        const PcdCloud c = parse_pcd(s, "m.pcd");
        EXPECT_EQ(c.xyz.size(), 3u * c.width * c.height);
        EXPECT_TRUE(c.rgb.empty() || c.rgb.size() == c.xyz.size());
      }
      ++parsed;
    } catch (const io::InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("m.", 0), 0u) << e.what();  // names the file
      ++refused;
    }
  }
  EXPECT_GT(refused, 1000);
  EXPECT_GT(parsed, 10);
}
