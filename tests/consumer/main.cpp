// Rolls out a zero-forcing DMP through the installed surgauto::core and checks it converges.
#include <cstdio>

#include <surgauto/core/dmp_rollout.hpp>

int main() {
  using namespace surgauto::core;
  DmpModel model;
  DmpParams p;
  p.basis_count = 10;
  if (model.configure(p) != Status::kOk) return 1;
  DmpRollout rollout;
  if (rollout.configure(model) != Status::kOk) return 2;
  rollout.start(Vec3(0, 0, 0), Vec3(0.2, 0.1, 0.0), 1.0);
  Status s = Status::kOk;
  while (s == Status::kOk) s = rollout.step();
  std::printf("consumer: %s after %lld steps\n", status_name(s), static_cast<long long>(rollout.steps()));
  return s == Status::kConverged ? 0 : 3;
}
