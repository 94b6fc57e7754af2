#pragma once
// The one place input files are read. A reader takes a regular file of bounded size, whole, or
// throws an InputError naming the path: a device (/dev/zero), a FIFO or a directory is refused
// before it is opened, a file over the limit before it is read, so no input makes a reader block
// or read without end.
#include <cstdint>
#include <string>

namespace surgauto::io {

/// The largest input file a reader takes: 256 MiB. The largest file a run reads today is an
/// uncompressed recorded session of the FLS task, 35 MiB (a frame's binary PCD at 1280 x 720 is
/// 15 MiB); a session's zstd frame decompresses to at most 2 GiB, checked by its own reader.
inline constexpr std::uint64_t kMaxInputFileBytes = std::uint64_t{256} << 20;

/// Throws InputError(path, 0, 0, ...) unless `path` names a regular file (symbolic links followed)
/// of at most `max_bytes`: `cannot_open` (e.g. "cannot open the URDF file") when there is nothing
/// there; "not a regular file (a character device ...)" or "is N bytes, more than the limit of M"
/// otherwise. Returns the size. For readers that hand the path to a library (assimp) or read it in lines.
std::uint64_t check_input_file(const std::string& path, const std::string& cannot_open = "cannot open file",
                      std::uint64_t max_bytes = kMaxInputFileBytes);

/// The whole file, after check_input_file(); never reads more than max_bytes + 1 bytes (a file
/// that grows past the limit while it is read is refused the same way).
std::string read_input_file(const std::string& path, const std::string& cannot_open = "cannot open file",
                            std::uint64_t max_bytes = kMaxInputFileBytes);

}  // namespace surgauto::io
