#pragma once
// Shared by the decoder fuzz targets: the InputError contract and a trap that names the target.
//   A bad input ends in io::InputError whose message starts with the input's name and a place:
//   "name:line[:column]: what", or for what belongs to no line (a missing setting or key)
//   "name: ... 'field' ..." or "name: key: what" (kLine); for formats without lines (JSON, binary) at least
//   "name: what" with a non-empty what naming the field or byte (kLineOrField).
// Anything else escaping the decoder is a failure: the target prints it and aborts.
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "surgauto/io/input_error.hpp"

namespace surgauto::fuzz {

enum class Place { kLine, kLineOrField };

[[noreturn]] inline void violated(const char* target, const std::string& what) {
  std::fprintf(stderr, "%s: %s\n", target, what.c_str());
  std::abort();
}

/// Whether what[at..] starts with a key and a colon ("rates.robot_hz: ...", "scenario: ...").
inline bool names_a_key(const std::string& what, std::size_t at) {
  std::size_t i = at;
  while (i < what.size() && (std::isalnum(static_cast<unsigned char>(what[i])) || what[i] == '_' || what[i] == '.')) ++i;
  return i > at && i < what.size() && what[i] == ':';
}

inline void check_input_error(const char* target, const io::InputError& e, const std::string& name, Place place) {
  const std::string what = e.what();
  if (e.file() != name || what.compare(0, name.size() + 1, name + ":") != 0)
    violated(target, "error without the input's name: " + what);
  if (place == Place::kLine && e.line() <= 0 && what.find('\'') == std::string::npos && !names_a_key(what, name.size() + 2))
    violated(target, "error without a line or a field: " + what);
  const std::size_t sep = what.find(": ", name.size());
  if (sep == std::string::npos || what.size() <= sep + 2) violated(target, "error that says nothing: " + what);
}

/// Runs decode(); an InputError is checked against the contract, any other exception aborts.
template <class F>
void expect_decoded_or_input_error(const char* target, const std::string& name, Place place, F&& decode) {
  try {
    decode();
  } catch (const io::InputError& e) {
    check_input_error(target, e, name, place);
  } catch (const std::exception& e) {
    violated(target, std::string("unexpected exception: ") + e.what());
  } catch (...) {
    violated(target, "unexpected non-standard exception");
  }
}

}  // namespace surgauto::fuzz
