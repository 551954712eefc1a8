#pragma once
// A GoogleTest fixture that runs the built `liespline` tool (LIESPLINE_CLI_PATH) in a fresh
// temporary directory per test and captures its exit status, stdout and stderr.

#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "liespline/io/spline_io.hpp"

namespace liespline::test {

namespace fs = std::filesystem;

struct ToolRun {
  int status = -1;  ///< exit status; -1 when killed by a signal (abort, sanitizer)
  std::string out, err;
};

inline std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

inline void write_text(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

inline std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(text);
  while (std::getline(in, part, separator)) parts.push_back(part);
  return parts;
}

/// '…' with embedded single quotes escaped, for the shell.
inline std::string quoted(const fs::path& path) {
  std::string text = "'";
  for (const char c : path.string()) text += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return text + "'";
}

/// The shared data directory (LIESPLINE_SHARED_DIR/data), or empty when absent.
inline fs::path shared_data_dir() {
  const char* shared = std::getenv("LIESPLINE_SHARED_DIR");
  if (shared == nullptr || !fs::is_directory(fs::path(shared) / "data")) return {};
  return fs::path(shared) / "data";
}

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) /
           ("liespline_cli_" + std::string(::testing::UnitTest::GetInstance()->current_test_suite()->name()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  /// Runs `liespline ARGUMENTS` (a shell word list) with stdout and stderr captured.
  ToolRun run(const std::string& arguments) const {
    const fs::path out = dir_ / "stdout", err = dir_ / "stderr";
    const std::string command =
        quoted(LIESPLINE_CLI_PATH) + " " + arguments + " >" + quoted(out) + " 2>" + quoted(err) + " </dev/null";
    const int raw = std::system(command.c_str());
    ToolRun result;
    result.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    result.out = read_text(out);
    result.err = read_text(err);
    return result;
  }

  fs::path file(const std::string& name, const std::string& text) const {
    write_text(dir_ / name, text);
    return dir_ / name;
  }

  template <class Spline>
  fs::path save(const Spline& spline, const std::string& name) const {
    io::save_spline(spline, dir_ / name);
    return dir_ / name;
  }

  fs::path dir_;
};

/// The "=DEFAULT" that a command's `--help` shows after `option`'s names and type, or "" when none.
inline std::string shown_default(const std::string& help, const std::string& option) {
  std::smatch match;
  if (!std::regex_search(help, match, std::regex("\n  " + option + "(?:[ ,][^\n=]*)?=(\\S+)"))) return "";
  return match[1];
}

/// The same as a number (NaN, and a failed expectation, when none is shown).
inline double shown_number(const std::string& help, const std::string& option) {
  const std::string shown = shown_default(help, option);
  EXPECT_FALSE(shown.empty()) << option;
  return shown.empty() ? std::nan("") : std::stod(shown);
}

/// How --help shows a switch's default.
inline std::string on_off(bool value) { return value ? "on" : "off"; }

}  // namespace liespline::test
