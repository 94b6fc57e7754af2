// A main() for fuzz targets built without libFuzzer, so that any compiler can run a corpus:
//
//   <target> [--mutations=N] [--seed=S] [--max-len=L] [--dump=I] [--verbose] <file-or-dir>...
//
// Runs LLVMFuzzerTestOneInput on every file (directories: their files, sorted by name), then on
// N mutations of those inputs made by a seeded generator with explicit state (splitmix64), so a
// run is reproducible: a failure prints the mutation index; --dump=I writes mutation I to
// ./fuzz-input-I and exits, to replay it under a debugger or the real fuzzer.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <csignal>
#include <unistd.h>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);
extern "C" __attribute__((weak)) int LLVMFuzzerInitialize(int* argc, char*** argv);

namespace {

// Which input is running, for the message of a crash.
volatile long g_current = -1;
volatile uint64_t g_seed = 0;

void on_crash(int sig) {
  char buf[160];
  const int n = std::snprintf(buf, sizeof buf, "replay: input %ld crashed (signal %d); rerun with --seed=%llu --dump=%ld (corpus inputs are -1)\n",
                              g_current, sig, static_cast<unsigned long long>(g_seed), g_current);
  if (n > 0) (void)!write(2, buf, static_cast<std::size_t>(n));
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

struct Rng {
  uint64_t s;
  uint64_t next() {
    uint64_t z = (s += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  std::size_t below(std::size_t n) { return n == 0 ? 0 : static_cast<std::size_t>(next() % n); }
};

std::vector<uint8_t> read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::vector<uint8_t>(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// One to four edits of the kinds libFuzzer also makes.
std::vector<uint8_t> mutate(const std::vector<std::vector<uint8_t>>& corpus, Rng& rng, std::size_t max_len) {
  std::vector<uint8_t> d = corpus.empty() ? std::vector<uint8_t>{} : corpus[rng.below(corpus.size())];
  static const uint8_t kInteresting[] = {0, 1, 0x7f, 0x80, 0xff, '<', '>', '/', '"', '#', ':', '0', '9', ' ', '\n'};
  const int edits = 1 + static_cast<int>(rng.below(4));
  for (int e = 0; e < edits; ++e) {
    switch (rng.below(7)) {
      case 0:  // flip a bit
        if (!d.empty()) d[rng.below(d.size())] ^= static_cast<uint8_t>(1u << rng.below(8));
        break;
      case 1:  // random byte
        if (!d.empty()) d[rng.below(d.size())] = static_cast<uint8_t>(rng.next());
        break;
      case 2:  // insert an interesting byte
        d.insert(d.begin() + static_cast<std::ptrdiff_t>(rng.below(d.size() + 1)), kInteresting[rng.below(sizeof kInteresting)]);
        break;
      case 3: {  // erase a range
        if (d.empty()) break;
        const std::size_t at = rng.below(d.size());
        const std::size_t n = 1 + rng.below(std::min<std::size_t>(d.size() - at, 64));
        d.erase(d.begin() + static_cast<std::ptrdiff_t>(at), d.begin() + static_cast<std::ptrdiff_t>(at + n));
        break;
      }
      case 4: {  // duplicate a range
        if (d.empty()) break;
        const std::size_t at = rng.below(d.size());
        const std::size_t n = 1 + rng.below(std::min<std::size_t>(d.size() - at, 256));
        const std::vector<uint8_t> piece(d.begin() + static_cast<std::ptrdiff_t>(at), d.begin() + static_cast<std::ptrdiff_t>(at + n));
        d.insert(d.begin() + static_cast<std::ptrdiff_t>(rng.below(d.size() + 1)), piece.begin(), piece.end());
        break;
      }
      case 5: {  // splice in a piece of another input
        if (corpus.empty()) break;
        const auto& o = corpus[rng.below(corpus.size())];
        if (o.empty()) break;
        const std::size_t at = rng.below(o.size());
        const std::size_t n = 1 + rng.below(std::min<std::size_t>(o.size() - at, 256));
        d.insert(d.begin() + static_cast<std::ptrdiff_t>(rng.below(d.size() + 1)), o.begin() + static_cast<std::ptrdiff_t>(at),
                 o.begin() + static_cast<std::ptrdiff_t>(at + n));
        break;
      }
      default:  // truncate
        if (!d.empty()) d.resize(rng.below(d.size() + 1));
        break;
    }
  }
  if (d.size() > max_len) d.resize(max_len);
  return d;
}

}  // namespace

int main(int argc, char** argv) {
  if (LLVMFuzzerInitialize) LLVMFuzzerInitialize(&argc, &argv);
  long mutations = 0;
  uint64_t seed = 1;
  std::size_t max_len = 1 << 20;
  long dump = -1;
  bool verbose = false;
  std::vector<std::filesystem::path> files;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.rfind("--mutations=", 0) == 0) mutations = std::atol(a.c_str() + 12);
    else if (a.rfind("--seed=", 0) == 0) seed = std::strtoull(a.c_str() + 7, nullptr, 10);
    else if (a.rfind("--max-len=", 0) == 0) max_len = std::strtoull(a.c_str() + 10, nullptr, 10);
    else if (a.rfind("--dump=", 0) == 0) dump = std::atol(a.c_str() + 7);
    else if (a == "--verbose") verbose = true;
    else if (std::filesystem::is_directory(a)) {
      std::vector<std::filesystem::path> in_dir;
      for (const auto& e : std::filesystem::directory_iterator(a))
        if (e.is_regular_file()) in_dir.push_back(e.path());
      std::sort(in_dir.begin(), in_dir.end());
      files.insert(files.end(), in_dir.begin(), in_dir.end());
    } else if (std::filesystem::is_regular_file(a)) {
      files.emplace_back(a);
    } else {
      std::fprintf(stderr, "replay: no such file or directory: %s\n", a.c_str());
      return 2;
    }
  }
  g_seed = seed;
  for (int sig : {SIGABRT, SIGSEGV, SIGILL, SIGFPE, SIGBUS}) std::signal(sig, on_crash);
  std::vector<std::vector<uint8_t>> corpus;
  for (const auto& f : files) {
    corpus.push_back(read_file(f));
    if (verbose) std::fprintf(stderr, "replay: %s\n", f.c_str());
    LLVMFuzzerTestOneInput(corpus.back().data(), corpus.back().size());
  }
  Rng rng{seed};
  for (long i = 0; i < mutations; ++i) {
    const std::vector<uint8_t> d = mutate(corpus, rng, max_len);
    if (i == dump) {
      const std::string out = "fuzz-input-" + std::to_string(i);
      std::ofstream(out, std::ios::binary).write(reinterpret_cast<const char*>(d.data()), static_cast<std::streamsize>(d.size()));
      std::printf("replay: wrote %s (%zu bytes)\n", out.c_str(), d.size());
      return 0;
    }
    if (verbose) std::fprintf(stderr, "replay: mutation %ld (%zu bytes)\n", i, d.size());
    g_current = i;
    LLVMFuzzerTestOneInput(d.data(), d.size());
  }
  std::printf("replay: %zu corpus inputs and %ld mutations (seed %llu) ran without a failure\n", corpus.size(), mutations,
              static_cast<unsigned long long>(seed));
  return 0;
}
