// Bounded reading of input files (read_file.hpp).
#include "surgauto/io/read_file.hpp"

#include <filesystem>
#include <fstream>
#include <system_error>

#include "surgauto/io/input_error.hpp"

namespace surgauto::io {

namespace {

namespace fs = std::filesystem;

const char* kind_of(fs::file_type t) {
  switch (t) {
    case fs::file_type::directory: return "a directory";
    case fs::file_type::character: return "a character device";
    case fs::file_type::block: return "a block device";
    case fs::file_type::fifo: return "a FIFO (named pipe)";
    case fs::file_type::socket: return "a socket";
    default: return "not a file";
  }
}

std::string too_big(std::uint64_t size, std::uint64_t max_bytes) {
  return "is " + std::to_string(size) + " bytes, more than the " + std::to_string(max_bytes) +
         " bytes an input file may have (io::kMaxInputFileBytes)";
}

}  // namespace

std::uint64_t check_input_file(const std::string& path, const std::string& cannot_open, std::uint64_t max_bytes) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) throw InputError(path, 0, 0, cannot_open);
  if (!fs::is_regular_file(st))
    throw InputError(path, 0, 0, std::string("not a regular file (") + kind_of(st.type()) + "): input files must be regular files");
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) throw InputError(path, 0, 0, cannot_open);
  if (size > max_bytes) throw InputError(path, 0, 0, too_big(size, max_bytes));
  return size;
}

std::string read_input_file(const std::string& path, const std::string& cannot_open, std::uint64_t max_bytes) {
  const std::uint64_t size = check_input_file(path, cannot_open, max_bytes);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, 0, cannot_open);
  std::string text;
  text.reserve(static_cast<std::size_t>(size));
  std::string chunk(std::size_t{1} << 16, '\0');
  while (in) {
    in.read(chunk.data(), static_cast<std::streamsize>(chunk.size()));
    const auto got = static_cast<std::size_t>(in.gcount());
    if (text.size() + got > max_bytes) throw InputError(path, 0, 0, too_big(text.size() + got, max_bytes) + " (it grew while read)");
    text.append(chunk.data(), got);
  }
  if (in.bad()) throw InputError(path, 0, 0, "read error");
  return text;
}

}  // namespace surgauto::io
