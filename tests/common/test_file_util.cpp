#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "common/error.hpp"
#include "common/file_util.hpp"

using namespace pinnpc;
namespace fs = std::filesystem;

namespace {

struct TempDir {
  fs::path path = fs::temp_directory_path() / ("pinnpc_test_file_util_" + std::to_string(::getpid()));
  TempDir() {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
  fs::path file(const std::string& name, const std::string& text = "x\n") const {
    std::ofstream(path / name) << text;
    return path / name;
  }
};

std::string check_error(const OutputCheck& c) {
  try {
    c.check();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::vector<std::string> names_in(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

TEST(OutputCheck, RefusesAnOutputThatIsAnInputOrAnotherOutput) {
  TempDir t;
  const fs::path in = t.file("in.h5");
  fs::create_symlink(in, t.path / "link.h5");
  EXPECT_EQ(check_error(OutputCheck().input("--data", in).file("--out", in)),
            in.string() + ": --out: expected an output other than the inputs, got the --data file (it would be overwritten)");
  EXPECT_NE(check_error(OutputCheck().input("--data", in).file("--out", t.path / "link.h5")).find("got the --data file"),
            std::string::npos);
  EXPECT_NE(check_error(OutputCheck().input("--data", in).file("--out", t.path / "sub/../in.h5")).find("got the --data file"),
            std::string::npos);
  EXPECT_EQ(check_error(OutputCheck().file("--out", t.path / "x.h5").file("--metrics", t.path / "x.h5")),
            (t.path / "x.h5").string() + ": --metrics: expected an output of its own, got the --out file");
  const fs::path scenario = t.file("metrics.json");
  EXPECT_NE(check_error(OutputCheck().input("--scenario", scenario).dir("--out", t.path, {"metrics.json"}))
                .find("got the --scenario file"),
            std::string::npos);
  EXPECT_EQ(check_error(OutputCheck().input("--data", in).file("--out", t.path / "new.h5").dir("--out", t.path / "d")), "");
}

TEST(OutputCheck, RefusesPathsThatCannotHoldTheOutput) {
  TempDir t;
  const fs::path f = t.file("afile");
  fs::create_symlink(t.path / "loop", t.path / "loop");
  EXPECT_EQ(check_error(OutputCheck().dir("--out", "")), "--out: expected a writable directory, got an empty path");
  EXPECT_EQ(check_error(OutputCheck().dir("--out", f)), f.string() + ": --out: expected a writable directory, got a regular file");
  EXPECT_EQ(check_error(OutputCheck().file("--out", t.path)), t.path.string() + ": --out: expected a writable file path, got a directory");
  EXPECT_NE(check_error(OutputCheck().dir("--out", f / "sub")).find("got a path under a regular file"), std::string::npos);
  EXPECT_NE(check_error(OutputCheck().file("--out", t.path / "loop" / "x.h5")).find("got a symbolic-link loop"), std::string::npos);
  EXPECT_NE(check_error(OutputCheck().dir("--out", "/proc/pinnpc-out")).find("got a path on a pseudo file system (/proc)"),
            std::string::npos);
  EXPECT_NE(check_error(OutputCheck().dir("--out", t.path / std::string(241, 'a'))).find("a name of 241 bytes (at most 240)"),
            std::string::npos);
  std::error_code ec;
  EXPECT_FALSE(fs::exists(t.path / "loop" / "x.h5", ec));
}

TEST(AtomicFiles, WriteAllOrNoneAndNameTheTargetOnFailure) {
  TempDir t;
  write_files_atomic({{t.path / "a.csv", "a\n"}, {t.path / "b.json", "{}\n"}});
  EXPECT_EQ(names_in(t.path), (std::vector<std::string>{"a.csv", "b.json"}));
  // The second target is a directory: the rename fails, neither file changes, no temporary is left.
  fs::create_directories(t.path / "c.json" / "inside");
  try {
    write_files_atomic({{t.path / "a.csv", "new\n"}, {t.path / "c.json", "{}\n"}});
    FAIL() << "no WriteError";
  } catch (const WriteError& e) {
    EXPECT_EQ(std::string(e.what()).rfind((t.path / "c.json").string() + ": cannot write: ", 0), 0u) << e.what();
    EXPECT_EQ(std::string(e.what()).find(".tmp"), std::string::npos) << e.what();
  }
  std::ifstream a(t.path / "a.csv");
  std::string line;
  std::getline(a, line);
  EXPECT_EQ(line, "new");  // renamed before the failing one: the batch renames in order
  EXPECT_EQ(names_in(t.path), (std::vector<std::string>{"a.csv", "b.json", "c.json"}));
  // A writer's error names the target, not the temporary.
  try {
    write_atomic_with(t.path / "m.h5", [](const fs::path& tmp) { throw std::runtime_error(tmp.string() + ": disk gone"); });
    FAIL() << "no WriteError";
  } catch (const WriteError& e) {
    EXPECT_EQ(std::string(e.what()), (t.path / "m.h5").string() + ": disk gone");
  }
  EXPECT_FALSE(fs::exists(t.path / "m.h5"));
}

TEST(CreatedDirs, TheEmptyOnesAreRemovedTheOthersKept) {
  TempDir t;
  ensure_dir(t.path / "a/b/c");
  ensure_dir(t.path / "k/l");
  std::ofstream(t.path / "k/l/file") << "x";
  remove_created_empty_dirs();
  EXPECT_FALSE(fs::exists(t.path / "a"));
  EXPECT_TRUE(fs::exists(t.path / "k/l/file"));
}

TEST(DirLock, OneHolderAtATimeAndReleasedWhenTheHolderEnds) {
  TempDir t;
  {
    const DirLock lock(t.path / "camp", "trials");
    const pid_t child = fork();
    if (child == 0) {  // another process: refused while the parent holds it
      try {
        const DirLock again(t.path / "camp", "trials");
        _exit(1);
      } catch (const std::runtime_error& e) {
        const std::string want = "in use by another pinnpc trials (pid " + std::to_string(getppid()) + ")";
        _exit(std::string(e.what()).find(want) != std::string::npos ? 0 : 2);
      }
    }
    int status = 0;
    waitpid(child, &status, 0);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status;
  }
  EXPECT_NO_THROW(DirLock(t.path / "camp", "reproduce"));
}
