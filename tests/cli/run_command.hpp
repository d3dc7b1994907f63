#pragma once
// The command-line tests' one helper: run `nanoplan ARGS` in a shell, capturing its exit status,
// stdout and stderr, in a scratch folder of this process.

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace nanoplan::testing {

/// What a command did.
struct Outcome {
  int code;              ///< exit status (-1: killed)
  std::string out, err;  ///< standard output and error
};

/// This process's scratch folder, empty on first use: a folder left by an earlier process of
/// the same id (ids come round again) would hold files a test expects not to exist.
inline std::filesystem::path scratch() {
  static std::filesystem::path dir = [] {
    auto d = std::filesystem::temp_directory_path() /
             ("nanoplan-cli-test-" + std::to_string(::getpid()));
    std::filesystem::remove_all(d);
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

/// The whole file (empty when it does not exist).
inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Runs the binary under test with `args` (shell words), standard input from `input`.
inline Outcome run(const std::string& args, const std::string& input = "/dev/null") {
  const auto out = scratch() / "stdout", err = scratch() / "stderr";
  const std::string cmd = std::string("'") + NANOPLAN_BINARY + "' " + args + " >'" + out.string() +
                          "' 2>'" + err.string() + "' <'" + input + "'";
  const int status = std::system(cmd.c_str());
  return Outcome{WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
}

}  // namespace nanoplan::testing
