// io::read_input_file, the one place input files are read: a regular file whole; a device, a
// FIFO or a directory refused before it is opened; a file over the limit refused before it is
// read; each with a message that starts with the path.
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "surgauto/io/input_error.hpp"
#include "surgauto/io/read_file.hpp"

using namespace surgauto;
namespace fs = std::filesystem;

namespace {

std::string scratch(const std::string& name) {
  const fs::path dir = fs::path(SURGAUTO_BINARY_DIR) / ("test_read_file-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return (dir / name).string();
}

// The message read_input_file throws for `path` ("" when it read the file).
std::string error_of(const std::string& path, std::uint64_t max_bytes = io::kMaxInputFileBytes) {
  try {
    (void)io::read_input_file(path, "cannot open the test file", max_bytes);
  } catch (const io::InputError& e) {
    EXPECT_EQ(e.file(), path);
    return e.what();
  }
  return "";
}

TEST(ReadInputFile, ReadsARegularFileWholeAndByteForByte) {
  const std::string path = scratch("bytes.bin");
  std::string bytes;
  for (int i = 0; i < 200000; ++i) bytes += static_cast<char>(i * 7 % 256);  // NULs and all, over several chunks
  std::ofstream(path, std::ios::binary) << bytes;
  EXPECT_EQ(io::read_input_file(path), bytes);
}

TEST(ReadInputFile, RefusesACharacterDeviceNamingIt) {
  // /dev/zero never ends: read as a file it would fill memory.
  EXPECT_EQ(error_of("/dev/zero"), "/dev/zero: not a regular file (a character device): input files must be regular files");
}

TEST(ReadInputFile, RefusesAFifoWithoutOpeningIt) {
  // Opening a FIFO that no one writes to blocks: the check comes first (a hang here is the failure).
  const std::string path = scratch("fifo");
  fs::remove(path);
  ASSERT_EQ(::mkfifo(path.c_str(), 0600), 0);
  EXPECT_EQ(error_of(path), path + ": not a regular file (a FIFO (named pipe)): input files must be regular files");
  fs::remove(path);
}

TEST(ReadInputFile, RefusesADirectory) {
  const std::string dir = fs::path(scratch("x")).parent_path().string();
  EXPECT_EQ(error_of(dir), dir + ": not a regular file (a directory): input files must be regular files");
}

TEST(ReadInputFile, MissingFileGivesTheReadersMessage) {
  EXPECT_EQ(error_of("/nonexistent/file.txt"), "/nonexistent/file.txt: cannot open the test file");
}

TEST(ReadInputFile, RefusesAFileOverTheLimitAndReadsOneAtIt) {
  const std::string path = scratch("eleven.txt");
  std::ofstream(path, std::ios::binary) << "0123456789\n";
  EXPECT_EQ(error_of(path, 11), "");
  EXPECT_EQ(error_of(path, 10),
            path + ": is 11 bytes, more than the 10 bytes an input file may have (io::kMaxInputFileBytes)");
  EXPECT_EQ(io::kMaxInputFileBytes, 256u * 1024 * 1024);  // the documented limit (docs/inputs.md)
}

TEST(ReadInputFile, ASymbolicLinkToARegularFileIsRead) {
  const std::string target = scratch("target.txt"), link = scratch("link.txt");
  std::ofstream(target) << "text\n";
  fs::remove(link);
  fs::create_symlink(target, link);
  EXPECT_EQ(io::read_input_file(link), "text\n");
  const std::string to_device = scratch("zero-link");
  fs::remove(to_device);
  fs::create_symlink("/dev/zero", to_device);
  EXPECT_NE(error_of(to_device).find(to_device + ": not a regular file (a character device)"), std::string::npos);
}

}  // namespace
