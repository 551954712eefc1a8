#include "plot_script.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <unistd.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include "liespline/core/errors.hpp"

extern char** environ;

namespace liespline::cli {
namespace {

std::string environment(const char* name, const std::string& fallback) {
  const char* value = std::getenv(name);
  return value != nullptr && *value != '\0' ? value : fallback;
}

std::string last_lines(const std::filesystem::path& path, std::size_t count) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  std::string text;
  for (std::size_t i = lines.size() > count ? lines.size() - count : 0; i < lines.size(); ++i) {
    text += "\n  " + lines[i];
  }
  return text;
}

}  // namespace

std::filesystem::path plot_script_path(const std::string& name) {
  const std::string configured = environment("LIESPLINE_PLOTS_SCRIPT", "");
  if (!configured.empty()) {
    return name == kDemoPlotScript ? std::filesystem::path(configured) : std::filesystem::path(configured).parent_path() / name;
  }
  std::error_code error;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", error);
  if (!error) {
    const std::filesystem::path installed = exe.parent_path().parent_path() / "share" / "liespline" / name;
    if (std::filesystem::exists(installed, error)) return installed;
  }
  return std::filesystem::path(LIESPLINE_SOURCE_PLOTS_SCRIPT).parent_path() / name;
}

void run_plot_script(const std::filesystem::path& directory, const std::string& script_name) {
  const std::string python = environment("LIESPLINE_PYTHON", "/usr/bin/python3");
  const std::string script = plot_script_path(script_name).string();
  const std::filesystem::path log = directory / "plots.log";
  std::vector<std::string> arguments = {python, script, directory.string()};
  std::vector<char*> argv;
  for (std::string& a : arguments) argv.push_back(a.data());
  argv.push_back(nullptr);
  // The environment with MPLBACKEND=Agg (replacing any other backend).
  std::vector<std::string> variables = {"MPLBACKEND=Agg"};
  for (char** e = environ; *e != nullptr; ++e) {
    if (std::strncmp(*e, "MPLBACKEND=", 11) != 0) variables.emplace_back(*e);
  }
  std::vector<char*> envp;
  for (std::string& v : variables) envp.push_back(v.data());
  envp.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, python.c_str(), &actions, nullptr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) {
    throw Error("cannot draw the figures: cannot run " + python + ": " + std::strerror(spawned) +
                " (the figures need Debian's python3 with python3-matplotlib)");
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw Error(std::string("cannot draw the figures: waitpid failed: ") + std::strerror(errno));
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    const std::string how = WIFEXITED(status) ? "exited with status " + std::to_string(WEXITSTATUS(status))
                                              : "was killed by signal " + std::to_string(WTERMSIG(status));
    throw Error("cannot draw the figures: " + python + " " + script + " " + how + " (is python3-matplotlib " +
                "installed? apt-get install python3-matplotlib); its last output:" + last_lines(log, 6));
  }
  std::error_code ignored;
  std::filesystem::remove(log, ignored);
}

}  // namespace liespline::cli
