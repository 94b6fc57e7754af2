#include "surgauto/io/csv.hpp"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include "surgauto/io/input_error.hpp"
#include "surgauto/io/number_format.hpp"
#include "surgauto/io/read_file.hpp"

namespace surgauto::io {
namespace {

std::string trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return std::string(s);
}

std::string read_file(const std::string& path) {
  return io::read_input_file(path);
}

}  // namespace

Demonstration parse_demonstration(const std::string& text, const std::string& name) {
  static const char* const kHeader[] = {"t", "x", "y", "z", "qw", "qx", "qy", "qz"};
  Demonstration d;
  d.source = name;
  bool header_seen = false;
  std::size_t columns = 4;  // 4: position only, 8: with the orientation
  int64_t line_no = 0;
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    const std::string_view line(text.data() + pos, end - pos);
    ++line_no;
    pos = end + 1;
    const std::string stripped = trim(line);
    if (stripped.empty() || stripped[0] == '#') continue;
    if (line.find('\0') != std::string_view::npos) throw InputError(name, line_no, 0, "binary data (NUL byte)");
    // Split into fields, remembering each field's column.
    std::vector<std::pair<std::string, int64_t>> fields;
    std::size_t f = 0;
    while (true) {
      const std::size_t comma = line.find(',', f);
      const std::size_t stop = comma == std::string_view::npos ? line.size() : comma;
      fields.emplace_back(trim(line.substr(f, stop - f)), static_cast<int64_t>(f) + 1);
      if (comma == std::string_view::npos) break;
      f = comma + 1;
    }
    if (!header_seen) {
      if (fields.size() != 4 && fields.size() != 8)
        throw InputError(name, line_no, 1,
                         "expected the header 't,x,y,z' or 't,x,y,z,qw,qx,qy,qz' (" + std::to_string(fields.size()) +
                             " columns found)");
      columns = fields.size();
      for (std::size_t i = 0; i < columns; ++i)
        if (fields[i].first != kHeader[i])
          throw InputError(name, line_no, fields[i].second,
                           "expected header column '" + std::string(kHeader[i]) + "', found '" + fields[i].first + "'");
      header_seen = true;
      continue;
    }
    if (fields.size() != columns)
      throw InputError(name, line_no, 1,
                       "expected " + std::to_string(columns) +
                           (columns == 4 ? " fields (t,x,y,z)" : " fields (t,x,y,z,qw,qx,qy,qz)") + ", found " +
                           std::to_string(fields.size()));
    double v[8];
    for (std::size_t i = 0; i < columns; ++i) {
      if (!parse_double(fields[i].first, v[i]))
        throw InputError(name, line_no, fields[i].second,
                         std::string("column '") + kHeader[i] + "': '" + fields[i].first + "' is not a number");
      if (!std::isfinite(v[i]))
        throw InputError(name, line_no, fields[i].second,
                         std::string("column '") + kHeader[i] + "': value must be finite, got '" + fields[i].first + "'");
    }
    if (!d.t.empty() && !(v[0] > d.t.back()))
      throw InputError(name, line_no, fields[0].second,
                       "time must increase strictly: " + fields[0].first + " after " + format_double(d.t.back()));
    if (columns == 8) {
      const double norm = std::sqrt(v[4] * v[4] + v[5] * v[5] + v[6] * v[6] + v[7] * v[7]);
      // Finite components whose squares overflow (near 1e308) have no finite norm to normalise by.
      if (!std::isfinite(norm))
        throw InputError(name, line_no, fields[4].second,
                         "the quaternion (qw,qx,qy,qz) is too large to normalise (its norm overflows): it names no orientation");
      if (!(norm >= kMinQuaternionNorm))
        throw InputError(name, line_no, fields[4].second,
                         "the quaternion (qw,qx,qy,qz) has norm " + format_double(norm) + ", below " +
                             format_double(kMinQuaternionNorm) + ": it names no orientation");
      d.q.insert(d.q.end(), {v[4], v[5], v[6], v[7]});
    }
    d.t.push_back(v[0]);
    d.x.insert(d.x.end(), {v[1], v[2], v[3]});
  }
  if (!header_seen)
    throw InputError(name, line_no, 0, "empty file: expected the header 't,x,y,z' (or 't,x,y,z,qw,qx,qy,qz') and samples");
  if (d.t.size() < 2)
    throw InputError(name, line_no, 0, "a demonstration needs at least two samples, found " + std::to_string(d.t.size()));
  return d;
}

Demonstration read_demonstration(const std::string& path) { return parse_demonstration(read_file(path), path); }

std::string format_demonstration(const Demonstration& demo, const std::vector<std::string>& comments) {
  const bool with_q = !demo.q.empty();
  if (demo.x.size() != 3 * demo.t.size() || (with_q && demo.q.size() != 4 * demo.t.size()))
    throw std::invalid_argument("format_demonstration: x must hold 3 and q 0 or 4 numbers per sample");
  std::string out;
  for (const auto& c : comments) out += "# " + c + "\n";
  out += with_q ? "t,x,y,z,qw,qx,qy,qz\n" : "t,x,y,z\n";
  for (int k = 0; k < demo.samples(); ++k) {
    append_double(out, demo.t[k]);
    for (int i = 0; i < 3; ++i) {
      out += ',';
      append_double(out, demo.x[3 * k + i]);
    }
    if (with_q)
      for (int i = 0; i < 4; ++i) {
        out += ',';
        append_double(out, demo.q[4 * k + i]);
      }
    out += '\n';
  }
  return out;
}

void write_demonstration(const std::string& path, const Demonstration& demo, const std::vector<std::string>& comments) {
  const std::string out = format_demonstration(demo, comments);
  std::ofstream f(path, std::ios::binary);
  if (!f || !(f << out)) throw InputError(path, 0, 0, "cannot write file");
}

std::string format_trajectory(const std::vector<TrajectorySample>& samples) {
  const bool with_q = !samples.empty() && samples.front().has_orientation;
  std::string out = with_q ? "t,x,y,z,vx,vy,vz,qw,qx,qy,qz,wx,wy,wz\n" : "t,x,y,z,vx,vy,vz\n";
  for (const auto& s : samples) {
    if (s.has_orientation != with_q)
      throw std::invalid_argument("format_trajectory: samples with and without orientation in one trajectory");
    append_double(out, s.t);
    for (int i = 0; i < 3; ++i) { out += ','; append_double(out, s.x[i]); }
    for (int i = 0; i < 3; ++i) { out += ','; append_double(out, s.v[i]); }
    if (with_q) {
      for (double c : {s.q.w(), s.q.x(), s.q.y(), s.q.z()}) { out += ','; append_double(out, c); }
      for (int i = 0; i < 3; ++i) { out += ','; append_double(out, s.w[i]); }
    }
    out += '\n';
  }
  return out;
}

void write_trajectory(const std::string& path, const std::vector<TrajectorySample>& samples) {
  std::ofstream f(path, std::ios::binary);
  if (!f || !(f << format_trajectory(samples))) throw InputError(path, 0, 0, "cannot write file");
}

}  // namespace surgauto::io
