// The surgauto program's motion subcommands end to end: the happy path, and bad input giving
// one clear line (file, line, column) and the documented exit code, never a crash.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace fs = std::filesystem;

namespace {

struct Result {
  int code;
  std::string output;
};

Result run(const std::string& args) {
  const std::string cmd = std::string(SURGAUTO_EXE) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return {-1, "popen failed"};
  std::string out;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status), out};
}

class CliMotion : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("surgauto_cli_" + std::to_string(::getpid()) + "_" +
                                         ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  void write(const std::string& name, const std::string& text) const { std::ofstream(path(name)) << text; }
  fs::path dir_;
};

TEST_F(CliMotion, DemosLearnRolloutPlot) {
  Result r = run("demos --count 3 --seed 5 --out " + path("demos"));
  ASSERT_EQ(r.code, 0) << r.output;
  r = run("learn --demo-dir " + path("demos/CarryAndLeave") + " --basis 30 --gesture CarryAndLeave --out " + path("c.dmp.json"));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("from 3 demonstrations"), std::string::npos) << r.output;
  r = run("rollout --dmp " + path("c.dmp.json") + " --start 0.4,0,0.01 --goal 0.6,-0.1,0.11 --peg 0.5,-0.05,0.08 "
          "--goal-change 0.8,0.62,-0.12,0.11 --out " + path("t.csv"));
  ASSERT_EQ(r.code, 0) << r.output;
  std::ifstream t(path("t.csv"));
  std::string header;
  std::getline(t, header);
  EXPECT_EQ(header, "t,x,y,z,vx,vy,vz");
  r = run("plot --dmp " + path("c.dmp.json") + " --demo-dir " + path("demos/CarryAndLeave") + " --peg 0.5,-0.05 --out " +
          path("p.png"));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_GT(fs::file_size(path("p.png")), 10000u);
}

TEST_F(CliMotion, MalformedCsvNamesFileLineAndColumn) {
  write("bad.csv", "t,x,y,z\n0,0,0,0\n0.1,0.1,oops,0\n");
  const Result r = run("learn --demo " + path("bad.csv") + " --out " + path("x.json"));
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_NE(r.output.find(path("bad.csv") + ":3:9: column 'y': 'oops' is not a number"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(path("x.json")));
}

TEST_F(CliMotion, NonIncreasingTimeAndTooFewSamples) {
  write("back.csv", "t,x,y,z\n0,0,0,0\n0.2,1,0,0\n0.1,2,0,0\n");
  Result r = run("learn --demo " + path("back.csv") + " --out " + path("x.json"));
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.output.find("back.csv:4:1: time must increase strictly"), std::string::npos) << r.output;
  write("one.csv", "t,x,y,z\n0,0,0,0\n");
  r = run("learn --demo " + path("one.csv") + " --out " + path("x.json"));
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.output.find("at least two samples"), std::string::npos) << r.output;
  write("nan.csv", "t,x,y,z\n0,0,0,0\n0.1,NaN,0,0\n");
  r = run("learn --demo " + path("nan.csv") + " --out " + path("x.json"));
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.output.find("nan.csv:3:5:"), std::string::npos) << r.output;
}

TEST_F(CliMotion, BasisBeyondCapacityAndBadDmpFiles) {
  write("ok.csv", "t,x,y,z\n0,0,0,0\n0.5,0.1,0,0\n1,0.2,0,0\n");
  Result r = run("learn --demo " + path("ok.csv") + " --basis 101 --out " + path("x.json"));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("exceeds the capacity of 100"), std::string::npos) << r.output;
  ASSERT_EQ(run("learn --demo " + path("ok.csv") + " --basis 10 --out " + path("ok.dmp.json")).code, 0);
  std::ifstream in(path("ok.dmp.json"));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::string unknown = text;
  unknown.replace(unknown.find("\"alpha\""), 7, "\"beta_x\"");
  write("unknown.json", unknown);
  r = run("rollout --dmp " + path("unknown.json") + " --out " + path("t.csv"));
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.output.find("unknown key 'beta_x'"), std::string::npos) << r.output;
  std::string version = text;
  version.replace(version.find("\"version\": 1"), 12, "\"version\": 7");
  write("version.json", version);
  r = run("rollout --dmp " + path("version.json") + " --out " + path("t.csv"));
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.output.find("unsupported version 7"), std::string::npos) << r.output;
  write("garbage.json", "{\"format\": ");
  r = run("rollout --dmp " + path("garbage.json") + " --out " + path("t.csv"));
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.output.find("not valid JSON"), std::string::npos) << r.output;
}

TEST_F(CliMotion, StartEqualsGoalAndBadNumbers) {
  write("ok.csv", "t,x,y,z\n0,0,0,0\n0.5,0.1,0,0\n1,0.2,0,0\n");
  ASSERT_EQ(run("learn --demo " + path("ok.csv") + " --basis 10 --out " + path("ok.dmp.json")).code, 0);
  Result r = run("rollout --dmp " + path("ok.dmp.json") + " --start 0.1,0.1,0.1 --goal 0.1,0.1,0.1 --out " + path("t.csv"));
  EXPECT_EQ(r.code, 0) << r.output;  // nothing to do: converged at once, no division by zero
  EXPECT_NE(r.output.find("converged"), std::string::npos) << r.output;
  r = run("rollout --dmp " + path("ok.dmp.json") + " --goal 0.1,nan,0.1 --out " + path("t.csv"));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("--goal"), std::string::npos) << r.output;
  r = run("rollout --dmp " + path("ok.dmp.json") + " --tau -1 --out " + path("t.csv"));
  EXPECT_EQ(r.code, 0) << r.output;  // tau <= 0 means "the demonstrations' duration"
  r = run("rollout --dmp " + path("ok.dmp.json") + " --dt 0 --out " + path("t.csv"));
  EXPECT_EQ(r.code, 2) << r.output;
  r = run("frobnicate");
  EXPECT_EQ(r.code, 2) << r.output;
}

}  // namespace
