#pragma once
// A fixed-size set of fact indices (a bitset of kMaxFacts bits in plain 64-bit words), the one
// data type of the rule engine: pre-conditions, effects and the facts of a tick are all FactSets.
// constexpr, noexcept and allocation-free; std::bitset is avoided because its test() may throw.
#include <array>
#include <cstdint>

#include "surgauto/core/capacity.hpp"

namespace surgauto::core {

class FactSet {
 public:
  static constexpr int kWords = (kMaxFacts + 63) / 64;

  constexpr FactSet() noexcept = default;

  /// Sets fact i (ignored when i is outside [0, kMaxFacts)).
  constexpr void set(int i, bool value = true) noexcept {
    if (i < 0 || i >= kMaxFacts) return;
    const uint64_t bit = uint64_t{1} << (i % 64);
    if (value) words_[i / 64] |= bit;
    else words_[i / 64] &= ~bit;
  }
  /// Whether fact i holds (false outside [0, kMaxFacts)).
  constexpr bool test(int i) const noexcept {
    if (i < 0 || i >= kMaxFacts) return false;
    return (words_[i / 64] >> (i % 64)) & 1u;
  }
  /// Every fact of `other` holds here.
  constexpr bool contains_all(const FactSet& other) const noexcept {
    for (int w = 0; w < kWords; ++w)
      if ((words_[w] & other.words_[w]) != other.words_[w]) return false;
    return true;
  }
  /// No fact of `other` holds here.
  constexpr bool disjoint(const FactSet& other) const noexcept {
    for (int w = 0; w < kWords; ++w)
      if ((words_[w] & other.words_[w]) != 0) return false;
    return true;
  }
  constexpr FactSet& operator|=(const FactSet& other) noexcept {
    for (int w = 0; w < kWords; ++w) words_[w] |= other.words_[w];
    return *this;
  }
  constexpr bool empty() const noexcept {
    for (int w = 0; w < kWords; ++w)
      if (words_[w] != 0) return false;
    return true;
  }
  constexpr int count() const noexcept {
    int n = 0;
    for (int w = 0; w < kWords; ++w) n += __builtin_popcountll(words_[w]);
    return n;
  }
  constexpr uint64_t word(int w) const noexcept { return words_[w]; }
  friend constexpr bool operator==(const FactSet&, const FactSet&) noexcept = default;

 private:
  std::array<uint64_t, kWords> words_{};
};

}  // namespace surgauto::core
