#include "surgauto/camera/frame_io.hpp"

#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "surgauto/io/input_error.hpp"
#include "surgauto/io/number_format.hpp"
#include "surgauto/io/read_file.hpp"

namespace surgauto::camera {

namespace {

using io::InputError;

std::string slurp(const std::string& path) {
  return io::read_input_file(path);
}

void write_file(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error(path + ": cannot open for writing");
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error(path + ": write failed");
}

std::vector<std::string> split_ws(const std::string& line) {
  std::vector<std::string> out;
  std::istringstream ss(line);
  std::string w;
  while (ss >> w) out.push_back(w);
  return out;
}

bool parse_int(const std::string& s, long long& v) {
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

void append_float(std::string& out, float v) {
  if (std::isnan(v)) {
    out += "nan";
    return;
  }
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

uint32_t pack_rgb(const uint8_t* c) {
  return (static_cast<uint32_t>(c[0]) << 16) | (static_cast<uint32_t>(c[1]) << 8) | c[2];
}

struct Field {
  std::string name;
  int size = 4;
  char type = 'F';
  int count = 1;
  int offset = 0;  // bytes within a binary point
};

}  // namespace

void write_pcd(const std::string& path, const PcdCloud& cloud, PcdEncoding encoding) {
  const std::size_t n = static_cast<std::size_t>(cloud.width) * cloud.height;
  if (cloud.xyz.size() != 3 * n || (!cloud.rgb.empty() && cloud.rgb.size() != 3 * n))
    throw std::invalid_argument("write_pcd: cloud arrays do not match width*height");
  const bool rgb = !cloud.rgb.empty();
  std::string out;
  out += "# .PCD v0.7 - Point Cloud Data file format (surgauto)\nVERSION 0.7\n";
  out += rgb ? "FIELDS x y z rgb\nSIZE 4 4 4 4\nTYPE F F F U\nCOUNT 1 1 1 1\n"
             : "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n";
  out += "WIDTH " + std::to_string(cloud.width) + "\nHEIGHT " + std::to_string(cloud.height) +
         "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + std::to_string(n) + "\n";
  if (encoding == PcdEncoding::kAscii) {
    out += "DATA ascii\n";
    for (std::size_t i = 0; i < n; ++i) {
      for (int k = 0; k < 3; ++k) {
        append_float(out, cloud.xyz[3 * i + k]);
        out += k < 2 || rgb ? ' ' : '\n';
      }
      if (rgb) out += std::to_string(pack_rgb(&cloud.rgb[3 * i])) + "\n";
    }
  } else {
    out += "DATA binary\n";
    const std::size_t stride = rgb ? 16 : 12;
    const std::size_t start = out.size();
    out.resize(start + n * stride);
    char* p = out.data() + start;
    for (std::size_t i = 0; i < n; ++i, p += stride) {
      std::memcpy(p, &cloud.xyz[3 * i], 12);
      if (rgb) {
        const uint32_t c = pack_rgb(&cloud.rgb[3 * i]);
        std::memcpy(p + 12, &c, 4);
      }
    }
  }
  write_file(path, out);
}

PcdCloud parse_pcd(const std::string& bytes, const std::string& name) {
  std::vector<Field> fields;
  long long width = -1, height = -1, points = -1;
  std::string data;
  std::size_t pos = 0;
  int line_no = 0;
  bool have_size = false, have_type = false;
  while (data.empty()) {
    if (pos >= bytes.size()) throw InputError(name, line_no, 0, "PCD header ends before its DATA line");
    std::size_t eol = bytes.find('\n', pos);
    if (eol == std::string::npos) eol = bytes.size();
    std::string line = bytes.substr(pos, eol - pos);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    pos = eol + 1;
    ++line_no;
    const auto w = split_ws(line);
    if (w.empty() || w[0][0] == '#') continue;
    const std::string& key = w[0];
    auto fail = [&](const std::string& what) -> void { throw InputError(name, line_no, 1, what); };
    auto count_matches = [&]() {
      if (w.size() - 1 != fields.size())
        fail(key + ": expected " + std::to_string(fields.size()) + " entries (one per field), got " +
             std::to_string(w.size() - 1));
    };
    if (key == "VERSION") {
      continue;
    } else if (key == "FIELDS") {
      if (w.size() < 2) fail("FIELDS: expected at least one field name");
      for (std::size_t k = 1; k < w.size(); ++k) fields.push_back({w[k]});
    } else if (key == "SIZE" || key == "COUNT") {
      if (fields.empty()) fail(key + " before FIELDS");
      count_matches();
      for (std::size_t k = 1; k < w.size(); ++k) {
        long long v = 0;
        if (!parse_int(w[k], v) || v < 1 || v > 1024) fail(key + ": '" + w[k] + "' is not a positive integer");
        (key == "SIZE" ? fields[k - 1].size : fields[k - 1].count) = static_cast<int>(v);
      }
      have_size = have_size || key == "SIZE";
    } else if (key == "TYPE") {
      if (fields.empty()) fail("TYPE before FIELDS");
      count_matches();
      for (std::size_t k = 1; k < w.size(); ++k) {
        if (w[k].size() != 1 || std::string("FUI").find(w[k][0]) == std::string::npos)
          fail("TYPE: '" + w[k] + "' is not one of F, U, I");
        fields[k - 1].type = w[k][0];
      }
      have_type = true;
    } else if (key == "WIDTH" || key == "HEIGHT" || key == "POINTS") {
      long long v = 0;
      if (w.size() != 2 || !parse_int(w[1], v) || v < 0) fail(key + ": expected one non-negative integer");
      (key == "WIDTH" ? width : key == "HEIGHT" ? height : points) = v;
    } else if (key == "VIEWPOINT") {
      continue;
    } else if (key == "DATA") {
      if (w.size() != 2) fail("DATA: expected ascii or binary");
      data = w[1];
      if (data == "binary_compressed") fail("DATA binary_compressed is not supported (write ascii or binary)");
      if (data != "ascii" && data != "binary") fail("DATA: '" + data + "' is not ascii or binary");
    } else {
      fail("unknown PCD header line '" + key + "'");
    }
  }
  const int header_lines = line_no;
  auto fail_header = [&](const std::string& what) -> void { throw InputError(name, header_lines, 0, what); };
  if (fields.empty() || !have_size || !have_type) fail_header("PCD header lacks FIELDS, SIZE or TYPE");
  if (width < 1 || height < 1) fail_header("PCD header lacks a positive WIDTH and HEIGHT");
  if (width > 8192 || height > 8192) fail_header("PCD WIDTH and HEIGHT must be at most 8192");
  if (points < 0) points = width * height;
  if (points != width * height)
    fail_header("POINTS " + std::to_string(points) + " != WIDTH*HEIGHT " + std::to_string(width * height) +
                " (only organised clouds are accepted)");
  int ix = -1, iy = -1, iz = -1, ic = -1, offset = 0, values_per_point = 0;
  for (int k = 0; k < static_cast<int>(fields.size()); ++k) {
    auto& f = fields[k];
    f.offset = offset;
    offset += f.size * f.count;
    if (offset > (1 << 20)) fail_header("a point of more than 1 MiB (SIZE x COUNT summed over the fields)");  // and no int overflow
    values_per_point += f.count;
    int* slot = f.name == "x" ? &ix : f.name == "y" ? &iy : f.name == "z" ? &iz
              : (f.name == "rgb" || f.name == "rgba") ? &ic : nullptr;
    if (!slot) continue;
    if (*slot >= 0) fail_header("field '" + f.name + "' appears twice");
    *slot = k;
    if (f.count != 1) fail_header("field '" + f.name + "' must have COUNT 1");
    if (slot == &ic) {
      if (f.size != 4 || f.type == 'I') fail_header("field '" + f.name + "' must be 4 bytes of type F or U (packed)");
    } else if (f.type != 'F' || (f.size != 4 && f.size != 8)) {
      fail_header("field '" + f.name + "' must be TYPE F with SIZE 4 or 8, got " + f.type + " " +
                  std::to_string(f.size));
    }
  }
  if (ix < 0 || iy < 0 || iz < 0) fail_header("PCD fields must include x, y and z");

  PcdCloud cloud;
  cloud.width = static_cast<int>(width);
  cloud.height = static_cast<int>(height);
  const std::size_t n = static_cast<std::size_t>(points);
  // Check the data can be there before allocating for it (a header may claim 8192 x 8192).
  const std::size_t have = bytes.size() - std::min(pos, bytes.size());
  if (data == "binary" && have < n * static_cast<std::size_t>(offset))
    throw InputError(name, 0, 0, "truncated binary PCD: expected " + std::to_string(n * static_cast<std::size_t>(offset)) +
                                     " bytes of point data after the header (byte " + std::to_string(pos) +
                                     "), found " + std::to_string(have));
  if (data == "ascii" && have < n * 2 * static_cast<std::size_t>(values_per_point))  // "v " per value at least
    throw InputError(name, header_lines + 1, 0, "truncated ascii PCD: " + std::to_string(n) + " points of " +
                                                    std::to_string(values_per_point) + " values cannot fit in the " +
                                                    std::to_string(have) + " bytes after the header");
  cloud.xyz.resize(3 * n);
  if (ic >= 0) cloud.rgb.resize(3 * n);
  const int xyz_fields[3] = {ix, iy, iz};
  auto unpack = [&](std::size_t i, uint32_t c) {
    cloud.rgb[3 * i] = static_cast<uint8_t>(c >> 16);
    cloud.rgb[3 * i + 1] = static_cast<uint8_t>(c >> 8);
    cloud.rgb[3 * i + 2] = static_cast<uint8_t>(c);
  };

  if (data == "binary") {
    const char* base = bytes.data() + pos;
    for (std::size_t i = 0; i < n; ++i) {
      const char* p = base + i * offset;
      for (int k = 0; k < 3; ++k) {
        const Field& f = fields[xyz_fields[k]];
        if (f.size == 4) {
          float v;
          std::memcpy(&v, p + f.offset, 4);
          cloud.xyz[3 * i + k] = v;
        } else {
          double v;
          std::memcpy(&v, p + f.offset, 8);
          cloud.xyz[3 * i + k] = static_cast<float>(v);
        }
      }
      if (ic >= 0) {
        uint32_t c;
        std::memcpy(&c, p + fields[ic].offset, 4);
        unpack(i, c);
      }
    }
    return cloud;
  }

  // ascii: one point per line, values_per_point numbers.
  std::vector<std::string> tok;
  for (std::size_t i = 0; i < n; ++i) {
    ++line_no;
    if (pos >= bytes.size())
      throw InputError(name, line_no, 0, "truncated ascii PCD: expected " + std::to_string(n) +
                                              " points, the file ends after " + std::to_string(i));
    std::size_t eol = bytes.find('\n', pos);
    if (eol == std::string::npos) eol = bytes.size();
    tok = split_ws(bytes.substr(pos, eol - pos));
    pos = eol + 1;
    if (static_cast<int>(tok.size()) != values_per_point)
      throw InputError(name, line_no, 1, "expected " + std::to_string(values_per_point) + " values, got " +
                                              std::to_string(tok.size()));
    // Token index of each field's first value.
    auto token_of = [&](int field) {
      int t = 0;
      for (int k = 0; k < field; ++k) t += fields[k].count;
      return t;
    };
    for (int k = 0; k < 3; ++k) {
      const std::string& s = tok[token_of(xyz_fields[k])];
      double v = 0;
      if (s == "nan" || s == "NaN" || s == "-nan")
        v = std::nan("");
      else if (!io::parse_double(s, v))
        throw InputError(name, line_no, 1, "'" + s + "' is not a number");
      cloud.xyz[3 * i + k] = static_cast<float>(v);
    }
    if (ic >= 0) {
      const std::string& s = tok[token_of(ic)];
      long long c = 0;
      if (fields[ic].type == 'U' && parse_int(s, c) && c >= 0 && c <= 0xFFFFFFFFll) {
        unpack(i, static_cast<uint32_t>(c));
      } else {
        double v = 0;
        if (!io::parse_double(s, v)) throw InputError(name, line_no, 1, "rgb: '" + s + "' is not a number");
        const float f = static_cast<float>(v);  // PCL writes packed rgb as a float's bits
        uint32_t bits;
        std::memcpy(&bits, &f, 4);
        unpack(i, bits);
      }
    }
  }
  return cloud;
}

PcdCloud read_pcd(const std::string& path) { return parse_pcd(slurp(path), path); }

std::string camera_json(const scene::CameraModel& c, int64_t time_ns) {
  std::string out = "{\n  \"width\": " + std::to_string(c.width) + ",\n  \"height\": " + std::to_string(c.height);
  const std::pair<const char*, double> k[] = {{"fx", c.fx}, {"fy", c.fy}, {"cx", c.cx}, {"cy", c.cy}};
  for (const auto& [key, v] : k) {
    out += ",\n  \"";
    out += key;
    out += "\": ";
    io::append_double(out, v);
  }
  out += ",\n  \"base_from_camera\": [";
  const Eigen::Matrix4d m = c.base_from_camera.matrix();
  for (int r = 0; r < 4; ++r) {
    out += r ? ", [" : "[";
    for (int col = 0; col < 4; ++col) {
      if (col) out += ", ";
      io::append_double(out, m(r, col));
    }
    out += "]";
  }
  out += "],\n  \"time_ns\": " + std::to_string(time_ns) + "\n}\n";
  return out;
}

void parse_camera_json(const std::string& text, const std::string& name, scene::CameraModel& c,
                       int64_t& time_ns) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // Line and column from the byte offset.
    int64_t line = 1, col = 1;
    for (std::size_t i = 0; i + 1 < e.byte && i < text.size(); ++i) {
      if (text[i] == '\n') {
        ++line;
        col = 1;
      } else {
        ++col;
      }
    }
    throw InputError(name, line, col, std::string("JSON syntax: ") + e.what());
  } catch (const nlohmann::json::exception& e) {  // out_of_range: a number beyond a double, no offset given
    throw InputError(name, io::line_of(text, io::quoted_token(e.what())), 0, std::string("JSON: ") + e.what());
  }
  auto fail = [&](const std::string& what) -> void { throw InputError(name, 0, 0, what); };
  if (!j.is_object()) fail("expected a JSON object");
  for (const auto& [key, v] : j.items()) {
    (void)v;
    static const char* known[] = {"width", "height", "fx", "fy", "cx", "cy", "base_from_camera", "time_ns"};
    bool ok = false;
    for (const char* k : known) ok = ok || key == k;
    if (!ok) fail("unknown key '" + key + "'");
  }
  auto number = [&](const char* key) {
    if (!j.contains(key)) fail(std::string("missing key '") + key + "'");
    const auto& v = j[key];
    if (!v.is_number()) fail(std::string(key) + ": expected a number (NaN and Inf are written as null or strings)");
    const double d = v.get<double>();
    if (!std::isfinite(d)) fail(std::string(key) + ": must be finite");
    return d;
  };
  const double w = number("width"), h = number("height");
  if (w != std::floor(w) || h != std::floor(h) || w < 1 || h < 1 || w > 8192 || h > 8192)
    fail("width and height must be whole numbers 1..8192");
  c.width = static_cast<int>(w);
  c.height = static_cast<int>(h);
  c.fx = number("fx");
  c.fy = number("fy");
  c.cx = number("cx");
  c.cy = number("cy");
  if (!(c.fx > 0) || !(c.fy > 0)) fail("fx and fy must be > 0");
  if (!j.contains("base_from_camera")) fail("missing key 'base_from_camera'");
  const auto& m = j["base_from_camera"];
  if (!m.is_array() || m.size() != 4) fail("base_from_camera: expected 4 rows of 4 numbers");
  Eigen::Matrix4d mat;
  for (int r = 0; r < 4; ++r) {
    if (!m[r].is_array() || m[r].size() != 4) fail("base_from_camera: expected 4 rows of 4 numbers");
    for (int col = 0; col < 4; ++col) {
      if (!m[r][col].is_number()) fail("base_from_camera: entry (" + std::to_string(r) + "," + std::to_string(col) + ") is not a finite number");
      mat(r, col) = m[r][col].get<double>();
      if (!std::isfinite(mat(r, col))) fail("base_from_camera: entries must be finite");
    }
  }
  const Eigen::Matrix3d rot = mat.topLeftCorner<3, 3>();
  if ((rot.transpose() * rot - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-6 || rot.determinant() < 0)
    fail("base_from_camera: the upper 3x3 block is not a rotation");
  if ((mat.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 0)
    fail("base_from_camera: the last row must be 0 0 0 1");
  c.base_from_camera.matrix() = mat;
  time_ns = 0;
  if (j.contains("time_ns")) {
    if (!j["time_ns"].is_number_integer()) fail("time_ns: expected a whole number of nanoseconds");
    time_ns = j["time_ns"].get<int64_t>();
  }
}

void write_png(const std::string& path, int width, int height, const std::vector<uint8_t>& rgb) {
  if (rgb.size() != static_cast<std::size_t>(width) * height * 3)
    throw std::invalid_argument("write_png: image size does not match width*height");
  cv::Mat img(height, width, CV_8UC3);
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u) {
      const uint8_t* s = &rgb[3 * (static_cast<std::size_t>(v) * width + u)];
      img.at<cv::Vec3b>(v, u) = cv::Vec3b(s[2], s[1], s[0]);
    }
  if (!cv::imwrite(path, img)) throw std::runtime_error(path + ": cannot write PNG");
}

namespace {
// The PNG signature and its chunks up to IEND, without the ancillary chunks (a lower-case first
// letter) other than tRNS. It ends before a chunk whose declared length runs past the file (libpng
// allocates what a chunk declares before it reads it); the decoder then refuses the file.
std::string critical_chunks(const std::string& png) {
  std::string out = png.substr(0, 8);
  std::size_t at = 8;
  while (at + 8 <= png.size()) {
    uint32_t len = 0;
    for (std::size_t k = 0; k < 4; ++k) len = (len << 8) | static_cast<unsigned char>(png[at + k]);
    const std::string type = png.substr(at + 4, 4);
    const std::size_t end = at + 12 + static_cast<std::size_t>(len);
    if (end > png.size()) return out;  // its declared length runs past the file: the decoder must not allocate it
    const bool ancillary = (static_cast<unsigned char>(type[0]) & 0x20) != 0;
    if (!ancillary || type == "tRNS") out.append(png, at, end - at);
    at = end;
    if (type == "IEND") return out;
  }
  out.append(png, at, std::string::npos);
  return out;
}
}  // namespace

std::vector<uint8_t> decode_png(const std::string& bytes, const std::string& name, int& width, int& height) {
  // The size from the IHDR chunk is checked before decoding allocates for it.
  static const char kSignature[8] = {'\x89', 'P', 'N', 'G', '\r', '\n', '\x1a', '\n'};
  if (bytes.size() < 24 || bytes.compare(0, 8, kSignature, 8) != 0 || bytes.compare(12, 4, "IHDR") != 0)
    throw InputError(name, 0, 0, "not a readable PNG file (no PNG signature and IHDR chunk)");
  auto be32 = [&](std::size_t at) {
    uint32_t v = 0;
    for (std::size_t k = 0; k < 4; ++k) v = (v << 8) | static_cast<unsigned char>(bytes[at + k]);
    return v;
  };
  const uint32_t w = be32(16), h = be32(20);
  if (w < 1 || h < 1 || w > 8192 || h > 8192)
    throw InputError(name, 0, 0, "PNG IHDR: " + std::to_string(w) + "x" + std::to_string(h) +
                                     " (width and height must be 1..8192)");
  // Only the chunks that make the pixels reach the decoder: compressed ancillary chunks (zTXt,
  // iTXt, iCCP) inflate to sizes the file does not bound (a 100-byte zTXt asked libpng for 2 GB).
  const std::string pixels = critical_chunks(bytes);
  cv::Mat img;
  try {
    const cv::Mat raw(1, static_cast<int>(pixels.size()), CV_8UC1, const_cast<char*>(pixels.data()));
    img = cv::imdecode(raw, cv::IMREAD_COLOR);
  } catch (const cv::Exception& e) {
    throw InputError(name, 0, 0, std::string("PNG: ") + e.what());
  }
  if (img.empty() || img.type() != CV_8UC3) throw InputError(name, 0, 0, "not a readable 8-bit colour image (PNG expected)");
  width = img.cols;
  height = img.rows;
  std::vector<uint8_t> rgb(static_cast<std::size_t>(width) * height * 3);
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u) {
      const cv::Vec3b p = img.at<cv::Vec3b>(v, u);
      uint8_t* d = &rgb[3 * (static_cast<std::size_t>(v) * width + u)];
      d[0] = p[2];
      d[1] = p[1];
      d[2] = p[0];
    }
  return rgb;
}

std::vector<uint8_t> read_png(const std::string& path, int& width, int& height) {
  return decode_png(slurp(path), path, width, height);
}

void write_frame(const std::string& dir, const Frame& frame, PcdEncoding encoding) {
  std::filesystem::create_directories(dir);
  PcdCloud cloud{frame.width(), frame.height(), frame.xyz, frame.rgb};
  write_pcd(dir + "/cloud.pcd", cloud, encoding);
  write_png(dir + "/colour.png", frame.width(), frame.height(), frame.rgb);
  write_file(dir + "/camera.json", camera_json(frame.camera, frame.time_ns));
}

Frame read_frame(const std::string& dir) {
  if (!std::filesystem::is_directory(dir)) throw InputError(dir, 0, 0, "not a frame directory");
  Frame f;
  const std::string cam_path = dir + "/camera.json";
  parse_camera_json(slurp(cam_path), cam_path, f.camera, f.time_ns);
  const std::string pcd_path = dir + "/cloud.pcd";
  PcdCloud cloud = read_pcd(pcd_path);
  if (cloud.width != f.camera.width || cloud.height != f.camera.height)
    throw InputError(pcd_path, 0, 0, "cloud is " + std::to_string(cloud.width) + "x" + std::to_string(cloud.height) +
                                         " but camera.json says " + std::to_string(f.camera.width) + "x" +
                                         std::to_string(f.camera.height));
  const std::string png_path = dir + "/colour.png";
  int w = 0, h = 0;
  f.rgb = read_png(png_path, w, h);
  if (w != cloud.width || h != cloud.height)
    throw InputError(png_path, 0, 0, "image is " + std::to_string(w) + "x" + std::to_string(h) +
                                         " but the cloud is " + std::to_string(cloud.width) + "x" +
                                         std::to_string(cloud.height));
  f.xyz = std::move(cloud.xyz);
  return f;
}

}  // namespace surgauto::camera
