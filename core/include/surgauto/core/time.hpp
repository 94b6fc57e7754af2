#pragma once
// The core's one time base: integer nanoseconds. The controller's clock starts at 0 on the first
// step() after reset() and advances by the elapsed time of each tick the caller gives it
// (ControllerInput::period_ns), so every motion, interpolation and timer runs on the same clock
// whatever the control rate (250 Hz - 4 kHz) and however many cycles were missed. Integers are
// the source of truth; seconds are derived, never accumulated.
#include <cstdint>

namespace surgauto::core {

inline constexpr int64_t kNsPerMs = 1'000'000;
inline constexpr int64_t kNsPerS = 1'000'000'000;
/// The slowest and fastest control periods configure() accepts (250 Hz and 4 kHz).
inline constexpr int64_t kMinControlPeriodNs = kNsPerS / 4000;
inline constexpr int64_t kMaxControlPeriodNs = kNsPerS / 250;

/// Seconds of an integer duration (derived for arithmetic, never summed back; correctly rounded).
constexpr double seconds(int64_t ns) noexcept { return static_cast<double>(ns) / 1e9; }
/// The period of a rate in Hz, rounded to the nearest nanosecond (exact for 250, 500, 1000,
/// 2000 and 4000 Hz).
constexpr int64_t period_of_rate(int64_t hz) noexcept { return hz > 0 ? (kNsPerS + hz / 2) / hz : 0; }

}  // namespace surgauto::core
