// Batch commands killed with SIGKILL at random moments (a seeded generator picks them, so each
// run of the test tries the same delays) and started again end with the same bytes as a run
// that was never interrupted: `experiment`, `nav eval --shard`, `shapes dataset --shard` and
// `cascade train --resume`.

#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <iostream>
#include <random>
#include <set>
#include <thread>

#include "e2e_util.h"

namespace sv::e2e {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

// How one start of the command ended.
struct Attempt {
  bool killed = false;
  int code = -1;  // the exit code when it ended by itself
  double seconds = 0;
};

// Starts the CLI with `args` (output to `log`) and SIGKILLs it after `kill_after_s` unless it has
// ended by then.
Attempt RunOrKill(const std::string& args, const fs::path& log, double kill_after_s) {
  const std::string cmd =
      "exec " + std::string(SV_CLI) + " " + args + " > '" + log.string() + "' 2>&1 < /dev/null";
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  Attempt a;
  int status = 0;
  const auto deadline = start + std::chrono::duration<double>(kill_after_s);
  while (::waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() >= deadline) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      break;
    }
    std::this_thread::sleep_for(5ms);
  }
  a.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  a.killed = WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL;
  a.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return a;
}

// Runs `whole` to its end (the uninterrupted run, taking T), then `args` (the same work into
// another output) `kills` times, each start killed after a delay drawn from (0.05 s, 0.9 T) by
// a generator seeded with `seed` and resuming the last, and once more to its end; the number
// of starts that were killed.
int KillAndResume(const std::string& whole, const std::string& args, const fs::path& dir,
                  unsigned seed, int kills) {
  const Attempt w = RunOrKill(whole, dir / "whole.log", 240);
  EXPECT_EQ(w.code, 0) << Slurp(dir / "whole.log");
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> delay(0.05, std::max(0.1, 0.9 * w.seconds));
  int killed = 0;
  for (int k = 0; k < kills; ++k) {
    const Attempt a = RunOrKill(args, dir / ("start" + std::to_string(k) + ".log"), delay(gen));
    if (a.killed) {
      ++killed;
    } else {
      EXPECT_EQ(a.code, 0) << Slurp(dir / ("start" + std::to_string(k) + ".log"));
    }
  }
  std::cout << "killed " << killed << " of " << kills << " starts\n";
  const Attempt last = RunOrKill(args, dir / "last.log", 240);
  EXPECT_EQ(last.code, 0) << Slurp(dir / "last.log");
  return killed;
}

// The file's text without its lines that name a wall-clock figure.
std::string WithoutWallLines(const std::string& text) {
  std::istringstream in(text);
  std::string line, out;
  while (std::getline(in, line))
    if (line.find("\"wall_") == std::string::npos) out += line + "\n";
  return out;
}

// Every file of `a` is in `b` with the same bytes (JSON: but the wall-clock lines), and the
// reverse; the number of files.
int ExpectSameTree(const fs::path& a, const fs::path& b) {
  std::set<std::string> fa, fb;
  for (const auto& e : fs::recursive_directory_iterator(a))
    if (e.is_regular_file()) fa.insert(fs::relative(e.path(), a).string());
  for (const auto& e : fs::recursive_directory_iterator(b))
    if (e.is_regular_file()) fb.insert(fs::relative(e.path(), b).string());
  EXPECT_EQ(fa, fb);
  for (const std::string& f : fa) {
    std::string x = Slurp(a / f), y = Slurp(b / f);
    if (fs::path(f).extension() == ".json") {
      x = WithoutWallLines(x);
      y = WithoutWallLines(y);
    }
    EXPECT_TRUE(x == y) << f << " differs";
  }
  return static_cast<int>(fa.size());
}

TEST(KillResume, ExperimentEndsWithTheUninterruptedBytes) {
  const fs::path d = TempDir("kill_experiment");
  const std::string grid = "experiment " + std::string(SV_DATA) +
                           "/weka/us60.arff --lr 0.3,0.9 --epochs 25,50 --runs 3 --folds 5 --out ";
  const int killed =
      KillAndResume(grid + (d / "one").string(), grid + (d / "killed").string(), d, 1, 4);
  EXPECT_GE(killed, 1);
  EXPECT_GE(ExpectSameTree(d / "one", d / "killed"), 4);
}

TEST(KillResume, NavEvalShardEndsWithTheUninterruptedBytes) {
  const fs::path d = TempDir("kill_nav_eval");
  const std::string eval = "nav eval --runs 1 --seed 1 --scenario door,plain";
  const int killed = KillAndResume(eval + " --out " + (d / "one").string(),
                                   eval + " --shard 0/1 --out " + (d / "part").string(), d, 2, 3);
  EXPECT_GE(killed, 1);
  const Result m =
      RunCli(eval + " --merge " + (d / "part").string() + " --out " + (d / "merged").string());
  ASSERT_EQ(m.code, 0) << m.out;
  EXPECT_GE(ExpectSameTree(d / "one", d / "merged"), 4);
}

TEST(KillResume, ShapesDatasetShardEndsWithTheUninterruptedBytes) {
  const fs::path d = TempDir("kill_shapes_dataset");
  const std::string ds = "shapes dataset --scenario ru --samples 8 --seed 1000 --jobs 1";
  const int killed =
      KillAndResume(ds + " --out " + (d / "one.arff").string(),
                    ds + " --runs 30 --shard 0/1 --out " + (d / "part").string(), d, 4, 3);
  EXPECT_GE(killed, 1);
  const Result m =
      RunCli(ds + " --merge " + (d / "part").string() + " --out " + (d / "merged.arff").string());
  ASSERT_EQ(m.code, 0) << m.out;
  EXPECT_GT(Slurp(d / "one.arff").size(), 300u);
  EXPECT_TRUE(Slurp(d / "one.arff") == Slurp(d / "merged.arff"));
}

TEST(KillResume, CascadeTrainEndsWithTheUninterruptedBytes) {
  const fs::path d = TempDir("kill_cascade");
  const Result s = RunCli(
      "cascade samples --per-class 30 --negatives 30 --seed 3 --width 16 --height 12 --out " +
      (d / "samples").string());
  ASSERT_EQ(s.code, 0) << s.out;
  const std::string train = "cascade train --pos " + (d / "samples" / "pos").string() + " --neg " +
                            (d / "samples" / "neg").string() +
                            " --stages 5 --width 16 --height 12 --threads 1 --out ";
  const int killed = KillAndResume(train + (d / "one.xml").string(),
                                   train + (d / "killed.xml").string() + " --resume", d, 3, 4);
  EXPECT_GE(killed, 1);
  const std::string one = Slurp(d / "one.xml");
  EXPECT_GT(one.size(), 1000u);
  EXPECT_TRUE(one == Slurp(d / "killed.xml"));
}

}  // namespace
}  // namespace sv::e2e
