#pragma once
// A wait-free single-producer / single-consumer triple buffer: the hand-over between a non-real-time
// thread (camera, perception, a ROS subscriber) and the real-time loop, with no lock on either side.
//
// Three slots: the writer owns one ("back"), the reader owns one ("front"), the third sits in the
// middle. publish() swaps back and middle with one atomic exchange and marks the middle fresh;
// read() swaps front and middle only when the middle is fresh. Neither side ever waits or
// allocates (slots are assigned, never constructed, after set-up), and the reader always gets the
// latest complete value. realtime_tools::RealtimeBuffer (ros2_control) plays the same role.
#include <array>
#include <atomic>
#include <cstdint>

namespace surgauto::examples {

template <class T>
class TripleBuffer {
 public:
  TripleBuffer() = default;
  explicit TripleBuffer(const T& initial) { slots_.fill(initial); }

  /// Writer side: the slot to fill, then publish(). Only the writer thread calls these.
  T& back() noexcept { return slots_[back_]; }
  void publish() noexcept {
    const uint8_t old = middle_.exchange(static_cast<uint8_t>(back_ | kFresh), std::memory_order_acq_rel);
    back_ = static_cast<uint8_t>(old & kIndex);
  }
  void write(const T& value) noexcept {
    back() = value;
    publish();
  }

  /// Reader side: the latest published value (the same as last time when nothing new came).
  /// fresh (optional) says whether a new value arrived since the previous read().
  const T& read(bool* fresh = nullptr) noexcept {
    const bool is_new = (middle_.load(std::memory_order_relaxed) & kFresh) != 0;
    if (is_new) {
      const uint8_t old = middle_.exchange(front_, std::memory_order_acq_rel);
      front_ = static_cast<uint8_t>(old & kIndex);
    }
    if (fresh) *fresh = is_new;
    return slots_[front_];
  }

 private:
  static constexpr uint8_t kFresh = 0x4, kIndex = 0x3;
  std::array<T, 3> slots_{};
  uint8_t back_ = 0;                 // writer's
  alignas(64) std::atomic<uint8_t> middle_{1};
  alignas(64) uint8_t front_ = 2;    // reader's
  static_assert(std::atomic<uint8_t>::is_always_lock_free);
};

}  // namespace surgauto::examples
