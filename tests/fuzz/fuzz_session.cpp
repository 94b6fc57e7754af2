// Fuzz target: arbitrary bytes as a recorded session (session::decode_text + parse_session).
// Built twice: fuzz_session reads them as plain text ("fuzz.session.txt"), fuzz_session_zst as
// a zstd file ("fuzz.session.txt.zst", SURGAUTO_FUZZ_ZSTD). A session that parses formats to
// text that parses to the same session (format_session is a fixed point); a bad file is an
// InputError naming the file and, for the text, the line.
#include <cstdint>
#include <string>

#include "fuzz_check.hpp"
#include "surgauto/session/session.hpp"

using namespace surgauto;

#ifdef SURGAUTO_FUZZ_ZSTD
static const char* const kTarget = "fuzz_session_zst";
static const char* const kName = "fuzz.session.txt.zst";
#else
static const char* const kTarget = "fuzz_session";
static const char* const kName = "fuzz.session.txt";
#endif

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  std::string text;
  fuzz::expect_decoded_or_input_error(kTarget, kName, fuzz::Place::kLineOrField, [&] { text = session::decode_text(bytes, kName); });
#ifdef SURGAUTO_FUZZ_ZSTD
  if (text.empty() && !bytes.empty()) return 0;  // refused (checked above) or an empty frame
#endif
  fuzz::expect_decoded_or_input_error(kTarget, kName, fuzz::Place::kLine, [&] {
    const session::Session s = session::parse_session(text, kName);
    const std::string once = session::format_session(s);
    const std::string twice = session::format_session(session::parse_session(once, kName));
    if (once != twice) fuzz::violated(kTarget, "format_session() does not read back to itself");
    for (const auto& t : s.ticks)
      if (t.percept < -1 || t.percept >= static_cast<int32_t>(s.percepts.size())) fuzz::violated(kTarget, "a tick names an unknown percept");
  });
  return 0;
}
