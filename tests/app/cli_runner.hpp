#pragma once
// Runs the stickslip executable as a user would (an argument vector through posix_spawn, no shell)
// and captures its exit code, stdout and stderr; every test gets a fresh, empty directory of its
// own. Process also runs it in the background, to be killed (interruption tests).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <cerrno>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

extern char** environ;

namespace stickslip::testing {

namespace fs = std::filesystem;

struct CliResult {
  int exit_code = -1;  // 128 + signal if killed
  std::string out, err;
};

inline std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// STICKSLIP_TEST_TMP/<suite>.<test>, created empty.
inline fs::path fresh_test_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path dir = fs::path(STICKSLIP_TEST_TMP) / (std::string(info->test_suite_name()) + "." + info->name());
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// A running `stickslip ARGS...` (or another program) in `cwd`; stdout and stderr go to files there
// (tag in their names).
class Process {
 public:
  // `program`: what runs `stickslip ARGS...` (empty: the executable itself; e.g. mpirun ... stickslip).
  Process(const std::vector<std::string>& args, const fs::path& cwd, const std::string& tag = "cli",
          const std::vector<std::string>& program = {})
      : Process(stickslip_command(args, program), cwd, tag, Verbatim{}) {}
  // Another program, `command` exactly as given (command[0] its path), e.g. LAMMPS's lmp.
  static CliResult run_program(const std::vector<std::string>& command, const fs::path& cwd,
                               const std::string& tag = "program") {
    return Process(command, cwd, tag, Verbatim{}).wait();
  }

 private:
  struct Verbatim {};
  static std::vector<std::string> stickslip_command(const std::vector<std::string>& args,
                                                    const std::vector<std::string>& program) {
    std::vector<std::string> all = program;
    all.push_back(STICKSLIP_BINARY);
    all.insert(all.end(), args.begin(), args.end());
    return all;
  }
  Process(std::vector<std::string> command, const fs::path& cwd, const std::string& tag, Verbatim)
      : out_file_(cwd / ("." + tag + "_stdout")), err_file_(cwd / ("." + tag + "_stderr")) {
    std::vector<char*> argv;
    for (auto& a : command) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addchdir_np(&actions, cwd.c_str());
    posix_spawn_file_actions_addopen(&actions, 1, out_file_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&actions, 2, err_file_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int rc = posix_spawn(&pid_, argv[0], &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (rc != 0) pid_ = -1;
  }

 public:
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;
  ~Process() {
    if (pid_ > 0) {
      ::kill(pid_, SIGKILL);
      wait();
    }
  }
  void kill(int sig = SIGKILL) const {
    if (pid_ > 0) ::kill(pid_, sig);
  }
  CliResult wait() {
    CliResult r;
    if (pid_ <= 0) {
      r.err = "posix_spawn failed";
      return r;
    }
    int status = 0;
    while (waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
    pid_ = -1;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    r.out = slurp(out_file_);
    r.err = slurp(err_file_);
    fs::remove(out_file_);
    fs::remove(err_file_);
    return r;
  }

 private:
  pid_t pid_ = -1;
  fs::path out_file_, err_file_;
};

// Runs `stickslip ARGS...` in `cwd` (a fresh test directory when empty) and waits for it.
inline CliResult run_stickslip(const std::vector<std::string>& args, fs::path cwd = {}) {
  if (cwd.empty()) cwd = fresh_test_dir();
  return Process(args, cwd).wait();
}

// Names in `dir`, sorted (hidden files included).
inline std::vector<std::string> listing(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace stickslip::testing
