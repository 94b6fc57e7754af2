// Trips if any linked library switched on fast-math behaviour (flush-to-zero / denormals-are-zero,
// as crtfastmath.o does at start-up) or if fused multiply-add contraction crept into this build.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace {

TEST(FpTripwire, SubnormalsAreNotFlushed) {
  volatile double tiny = std::numeric_limits<double>::min();  // smallest normal
  volatile double half = tiny / 2.0;                           // subnormal unless FTZ is on
  EXPECT_NE(half, 0.0);
  EXPECT_EQ(std::fpclassify(half), FP_SUBNORMAL);
  volatile double back = half * 2.0;  // DAZ would read the subnormal as zero
  EXPECT_EQ(back, tiny);
}

TEST(FpTripwire, NoContractionIntoFusedMultiplyAdd) {
  // a*b + c rounded twice differs from fma(a, b, c) for these values; -ffp-contract=off keeps
  // the two roundings.
  volatile double a = 1.0 + std::ldexp(1.0, -27);
  volatile double b = 1.0 - std::ldexp(1.0, -27);
  volatile double c = -1.0;
  const double separate = a * b + c;
  const double fused = std::fma(a, b, c);
  EXPECT_NE(separate, fused);
  EXPECT_EQ(separate, 0.0);  // a*b rounds to 1 exactly, so the sum is 0
}

TEST(FpTripwire, NanStaysNan) {
  volatile double zero = 0.0;
  const double nan = zero / zero;
  EXPECT_TRUE(std::isnan(nan));  // -ffinite-math-only would let the compiler assume otherwise
}

}  // namespace
