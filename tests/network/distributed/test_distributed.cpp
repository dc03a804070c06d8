// Data-parallel training through the tstn binary: ranks are real processes on loopback.
#include <gtest/gtest.h>

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fcntl.h>
#include <map>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <thread>

#include "tstn/network/training/trainer.h"
#include "test_support.h"

extern char** environ;

namespace tstn {
namespace {

using Clock = std::chrono::steady_clock;

// Starts the tstn binary with `args`, stdout and stderr to `log`.
pid_t start(const std::vector<std::string>& args, const std::filesystem::path& log) {
  std::vector<std::string> argv{TSTN_BINARY};
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> c;
  for (auto& a : argv) c.push_back(a.data());
  c.push_back(nullptr);
  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  posix_spawn_file_actions_addopen(&files, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&files, 1, 2);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, TSTN_BINARY, &files, nullptr, c.data(), environ);
  posix_spawn_file_actions_destroy(&files);
  return rc == 0 ? pid : -1;
}

// Waits at most `seconds`; returns the exit code, or -1 on a signal, or -2 on timeout (then kills).
int wait_for(pid_t pid, double seconds) {
  const auto end = Clock::now() + std::chrono::duration<double>(seconds);
  while (Clock::now() < end) {
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
  return -2;
}

int run_tstn(const std::vector<std::string>& args, const std::filesystem::path& log, double seconds = 300) {
  const pid_t pid = start(args, log);
  return pid < 0 ? -3 : wait_for(pid, seconds);
}

std::vector<std::string> train_args(const std::string& data, const std::string& out) {
  return {"train", "--data", data, "--out", out, "--width", "16", "--global-hidden", "32", "--lstm-hidden", "16",
          "--lstm-layers", "1", "--validation", "4", "--threads", "1", "--seed", "3"};
}

class Distributed : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::TempDir;
    data_ = (dir_->path() / "data").string();
    ASSERT_EQ(run_tstn({"generate", "--body", "procedural:600", "--identities", "3+2", "--frames", "10", "--out", data_, "-q"},
                       dir_->path() / "generate.log"), 0);
  }
  static void TearDownTestSuite() { delete dir_; }
  static test::TempDir* dir_;
  static std::string data_;
};
test::TempDir* Distributed::dir_ = nullptr;
std::string Distributed::data_;

std::vector<nlohmann::json> jsonl(const std::filesystem::path& path) {
  std::vector<nlohmann::json> out;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) out.push_back(nlohmann::json::parse(line));
  return out;
}

TEST_F(Distributed, TwoRanksKeepOneModelAndMatchOneProcessWithTheGlobalBatch) {
  const auto dir = dir_->path();
  auto single = train_args(data_, (dir / "single.pt").string());
  for (const char* a : {"--epochs", "3", "--steps", "4", "--batch", "2"}) single.push_back(a);
  ASSERT_EQ(run_tstn(single, dir / "single.log"), 0) << test::read_text(dir / "single.log");
  auto ranks = train_args(data_, (dir / "ranks.pt").string());
  for (const char* a : {"--epochs", "3", "--steps", "4", "--batch", "1", "--nproc", "2"}) ranks.push_back(a);
  ASSERT_EQ(run_tstn(ranks, dir / "ranks.log"), 0) << test::read_text(dir / "ranks.log");
  // Every rank ends with the same parameters, bit for bit.
  const std::string log = test::read_text(dir / "ranks.log");
  const std::regex checksum("rank ([01]): .* parameter checksum ([0-9a-f]+)");
  std::map<std::string, std::string> sums;
  for (auto it = std::sregex_iterator(log.begin(), log.end(), checksum); it != std::sregex_iterator(); ++it) {
    sums[(*it)[1]] = (*it)[2];
  }
  ASSERT_EQ(sums.size(), 2u) << log;
  EXPECT_EQ(sums["0"], sums["1"]);
  // The loss curve is the single process's, up to float summation order.
  const auto a = jsonl(dir / "single.pt.jsonl"), b = jsonl(dir / "ranks.pt.jsonl");
  ASSERT_EQ(a.size(), 3u);
  ASSERT_EQ(b.size(), 3u);
  for (std::size_t e = 0; e < a.size(); ++e) {
    for (const char* key : {"loss_rec", "loss_int", "loss_ext", "loss_d", "loss_g", "val_rmsd"}) {
      const double x = a[e][key].get<double>(), y = b[e][key].get<double>();
      EXPECT_NEAR(x, y, 1e-3 * std::abs(x) + 1e-6) << key << " in epoch " << e + 1;
    }
  }
  // Only rank 0 wrote: one checkpoint, loadable, at the last step.
  EXPECT_EQ(network::load_model(dir / "ranks.pt").info.step, 12);
}

TEST_F(Distributed, ARankThatDiesEndsTheOtherWithinTheTimeoutAndTheCheckpointSurvives) {
  const auto dir = dir_->path();
  const std::string out = (dir / "killed.pt").string();
  const std::string store = "file:" + (dir / "killed.store").string();
  auto args = train_args(data_, out);
  for (const char* a : {"--epochs", "1000", "--steps", "2", "--world-size", "2", "--timeout", "10"}) args.push_back(a);
  auto rank0 = args, rank1 = args;
  for (const std::string& a : {std::string("--rank"), std::string("0"), std::string("--rendezvous"), store}) rank0.push_back(a);
  for (const std::string& a : {std::string("--rank"), std::string("1"), std::string("--rendezvous"), store}) rank1.push_back(a);
  const pid_t p0 = start(rank0, dir / "rank0.log"), p1 = start(rank1, dir / "rank1.log");
  ASSERT_GT(p0, 0);
  ASSERT_GT(p1, 0);
  // Wait for a checkpoint, then kill rank 1 mid-run.
  const auto deadline = Clock::now() + std::chrono::seconds(120);
  while (!std::filesystem::exists(out) && Clock::now() < deadline) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_TRUE(std::filesystem::exists(out)) << test::read_text(dir / "rank0.log");
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  kill(p1, SIGKILL);
  waitpid(p1, nullptr, 0);
  // No wall-clock bound on a loaded machine: the wait is long enough for any load, and still far
  // short of the 300 s default that an ignored --timeout would fall back to.
  const int code = wait_for(p0, 10 + 90);
  const std::string log = test::read_text(dir / "rank0.log");
  EXPECT_EQ(code, 1) << log;  // exited non-zero, did not hang (-2) or crash (-1)
  EXPECT_NE(log.find("another rank is gone or did not answer within 10 s"), std::string::npos) << log;
  // The last checkpoint is complete: it loads, and a single process resumes from it.
  const auto info = network::load_model(out).info;
  EXPECT_GT(info.step, 0);
  auto resume = train_args(data_, out);
  for (const std::string& a : {std::string("--epochs"), std::to_string(info.epoch + 1), std::string("--steps"),
                               std::string("2"), std::string("--resume")}) {
    resume.push_back(a);
  }
  EXPECT_EQ(run_tstn(resume, dir / "resume.log"), 0) << test::read_text(dir / "resume.log");
}

TEST_F(Distributed, ARankThatNeverJoinsEndsTheRunWithAClearMessage) {
  const auto dir = dir_->path();
  auto args = train_args(data_, (dir / "alone.pt").string());
  for (const std::string& a : {std::string("--world-size"), std::string("2"), std::string("--rank"), std::string("0"),
                               std::string("--timeout"), std::string("3"), std::string("--rendezvous"),
                               "file:" + (dir / "alone.store").string()}) {
    args.push_back(a);
  }
  const int code = run_tstn(args, dir / "alone.log", 3 + 90);  // a hang (-2) fails, with no tighter clock
  const std::string log = test::read_text(dir / "alone.log");
  EXPECT_EQ(code, 1) << log;
  EXPECT_NE(log.find("could not join the 2-rank group"), std::string::npos) << log;
  EXPECT_NE(log.find("within 3 s"), std::string::npos) << log;
  EXPECT_FALSE(std::filesystem::exists(dir / "alone.pt"));
}

}  // namespace
}  // namespace tstn
