// The settle judge (settle_judge.hpp).
#include "surgauto/core/settle_judge.hpp"

namespace surgauto::core {

void SettleJudge::reset() noexcept {
  start_ns_ = 0;
  corrections_ = 0;
  samples_ = 0;
  sample_time_ = -1;
  sample_error_ = correction_ = Vec3::Zero();
  confirmed_ = false;
}

void SettleJudge::start(int64_t now_ns) noexcept {
  start_ns_ = now_ns;
  samples_ = 0;
  sample_time_ = -1;
}

SettleAnswer SettleJudge::judge(int64_t now_ns, const WorldModel& w, int ring) noexcept {
  const int64_t seen = ring >= 0 ? w.ring_time(ring) : -1;
  SettleAnswer answer = now_ns - start_ns_ > p_->settle_timeout_ns ? SettleAnswer::kTimeout : SettleAnswer::kWait;
  bool centred = false;
  if (seen >= start_ns_ + p_->settle_ns && seen != sample_time_) {
    sample_time_ = seen;
    const Vec3 e = w.ring_peg_offset(ring);
    ++samples_;
    if (e.norm() <= p_->settle_tolerance || corrections_ >= p_->max_corrections) {
      answer = SettleAnswer::kSettled;
      centred = e.norm() <= p_->settle_tolerance;
      sample_error_ = e;
    } else if (samples_ > 1 && (e - sample_error_).norm() <= kAgreement) {
      const Vec3 mean = 0.5 * (e + sample_error_);
      if (mean.norm() < p_->max_correction) {
        correction_ = mean;
        ++corrections_;
        samples_ = 0;
        return SettleAnswer::kCorrect;
      }
      answer = SettleAnswer::kSettled;  // an error no slip in the fingers makes: perception, not placement
    } else {
      sample_error_ = e;
      if (samples_ >= kSamples) answer = SettleAnswer::kSettled;
    }
  }
  if (answer != SettleAnswer::kWait)
    confirmed_ = centred || samples_ == 0 || sample_error_.norm() <= on_peg_radius_;
  return answer;
}

}  // namespace surgauto::core
