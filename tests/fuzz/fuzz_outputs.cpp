// Fuzz target: arbitrary bytes as a session's outputs file (harness parse_outputs), and what
// parses exported as MCAP with a session of ticks at the outputs' times. A bad file is an
// InputError naming the file and the line; a file that parses exports to bytes that begin and end
// with the MCAP magic, with one /tf and one /controller message per line.
#include <cstdint>
#include <cstring>
#include <sstream>
#include <string>

#include "fuzz_check.hpp"
#include "session_mcap.hpp"
#include "surgauto/mcap/writer.hpp"

using namespace surgauto;

static const char* const kTarget = "fuzz_outputs";
static const char* const kName = "fuzz.outputs.txt";

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<harness::OutputRecord> outputs;
  bool parsed = false;
  fuzz::expect_decoded_or_input_error(kTarget, kName, fuzz::Place::kLine, [&] {
    outputs = harness::parse_outputs(text, kName);
    parsed = true;
  });
  if (!parsed || outputs.size() > 2000) return 0;
  session::Session s;
  s.percepts.emplace_back();
  for (const auto& o : outputs) {
    session::SessionTick t;
    t.time_ns = o.time_ns;
    t.percept = 0;
    s.ticks.push_back(t);
  }
  std::ostringstream out;
  std::map<std::string, uint64_t> counts;
  try {
    counts = harness::export_session_mcap(s, outputs, kName, out);
  } catch (const std::exception& e) {
    fuzz::violated(kTarget, std::string("the export of parsed outputs threw: ") + e.what());
  }
  const std::string bytes = out.str();
  if (bytes.size() < 16 || std::memcmp(bytes.data(), mcap::kMagic, 8) != 0 ||
      std::memcmp(bytes.data() + bytes.size() - 8, mcap::kMagic, 8) != 0)
    fuzz::violated(kTarget, "the MCAP file does not begin and end with the magic");
  if (counts["/tf"] != outputs.size() || counts["/controller"] != outputs.size())
    fuzz::violated(kTarget, "not one /tf and one /controller message per output line");
  return 0;
}
