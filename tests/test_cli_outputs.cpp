// End-to-end tests of how the `liespline` tool writes and refuses: every output path checked before
// the work starts, no temporary file left by SIGINT or SIGTERM, all of a run's files or none, an
// existing file's mode and a symbolic link kept, --help showing the library's defaults, and exit
// status 2 for usage errors and 1 for input errors with messages that name options, not C++.

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <functional>
#include <regex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "liespline/core/time.hpp"
#include "liespline/optimisation/fit_choice_names.hpp"
#include "liespline/optimisation/fit_orders.hpp"
#include "liespline/optimisation/trajectory_fitter.hpp"
#include "test_support/cli_fixture.hpp"

namespace liespline {
namespace {

namespace fs = std::filesystem;
using test::on_off;
using test::quoted;
using test::read_text;
using test::shown_default;
using test::shown_number;
using test::ToolRun;

fs::path example_spline() { return fs::path(LIESPLINE_SOURCE_DIR) / "examples" / "data" / "se3_handheld.json"; }

// The files `simulate` writes under --out-dir.
const std::vector<std::string> kSimulatedFiles = {"imu0/data.csv", "imu0/sensor.yaml", "poses_tum.txt",
                                                  "state_groundtruth_estimate0/data.csv", "ground_truth.json"};

class Outputs : public test::CliTest {
 protected:
  // 100 poses over 2 s: a fit with the defaults takes well under a second.
  fs::path poses() const {
    std::string text;
    for (int i = 0; i < 100; ++i) text += std::to_string(1 + i / 50.0) + " " + std::to_string(0.01 * i) + " 0 0 0 0 0 1\n";
    return file("poses.txt", text);
  }

  /// Starts the tool without a shell (stdout, stderr to files in dir_); `in_child` runs between
  /// fork and exec, with the child's process id, which the tool keeps.
  pid_t start(const std::vector<std::string>& arguments, const std::function<void(pid_t)>& in_child = {}) const {
    std::vector<std::string> words = {LIESPLINE_CLI_PATH};
    words.insert(words.end(), arguments.begin(), arguments.end());
    std::vector<char*> argv;
    for (std::string& w : words) argv.push_back(w.data());
    argv.push_back(nullptr);
    const std::string out = (dir_ / "stdout").string(), err = (dir_ / "stderr").string();
    const pid_t pid = ::fork();
    if (pid == 0) {
      ::signal(SIGINT, SIG_DFL);  // a test runner started in the background may ignore it
      ::dup2(::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644), STDOUT_FILENO);
      ::dup2(::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644), STDERR_FILENO);
      if (in_child) in_child(::getpid());
      ::execv(argv[0], argv.data());
      ::_exit(127);
    }
    return pid;
  }

  static int wait_for(pid_t pid) {
    int status = 0;
    ::waitpid(pid, &status, 0);
    return status;
  }

  /// Regular files below `root`, relative to it.
  static std::set<std::string> files_below(const fs::path& root) {
    std::set<std::string> files;
    if (!fs::exists(root)) return files;
    for (const auto& entry : fs::recursive_directory_iterator(root)) {
      if (entry.is_regular_file()) files.insert(fs::relative(entry.path(), root).string());
    }
    return files;
  }

  /// Everything in dir_ except the captured output streams.
  std::set<std::string> entries() const {
    std::set<std::string> names;
    for (const auto& entry : fs::recursive_directory_iterator(dir_)) {
      const std::string name = fs::relative(entry.path(), dir_).string();
      if (name != "stdout" && name != "stderr") names.insert(name);
    }
    return names;
  }
};

// ---- every output path is checked before the work starts ----

// Each command reads an input that does not exist: the output's error must come first, so the
// outputs are checked before any input is read (and long before a fit or simulation).
TEST_F(Outputs, EveryOutputPathIsCheckedBeforeTheWork) {
  const std::string missing_input = quoted(dir_ / "no-such-input");
  fs::create_directories(dir_ / "a-directory");
  test::write_text(dir_ / "a-file", "x");
  struct Case {
    std::string command;  // "{}" stands for the output path
    std::string option;
  };
  const std::vector<Case> file_outputs = {
      {"eval " + missing_input + " --rate 10 --out {}", "--out"},
      {"fit --poses " + missing_input + " --out {}", "--out"},
      {"fit --poses " + missing_input + " --out " + quoted(dir_ / "ok.json") + " --report-json {}", "--report-json"},
  };
  const std::vector<std::string> bad_files = {"missing/dir/out.txt", "a-directory", "a-file/out.txt"};
  const std::vector<std::string> why = {"the directory '" + (dir_ / "missing/dir").string() + "' does not exist",
                                        "it is a directory", "'" + (dir_ / "a-file").string() + "' is not a directory"};
  const std::set<std::string> before = entries();
  for (const Case& c : file_outputs) {
    for (std::size_t i = 0; i < bad_files.size(); ++i) {
      const fs::path path = dir_ / bad_files[i];
      const std::string command = std::regex_replace(c.command, std::regex("\\{\\}"), quoted(path));
      const ToolRun r = run(command);
      EXPECT_EQ(r.status, 1) << command << "\n" << r.err;
      EXPECT_NE(r.err.find(c.option + ": cannot write '" + path.string() + "': " + why[i]), std::string::npos)
          << command << "\n" << r.err;
      EXPECT_EQ(entries(), before) << command;  // nothing written, not even ok.json
    }
  }
  // The bias splines beside --out (with --bias-model random-walk-spline) are outputs too.
  fs::create_directories(dir_ / "fit_gyroscope_bias.json");
  const ToolRun bias = run("fit --poses " + missing_input + " --imu " + missing_input + " --imu-noise " +
                           missing_input + " --bias-model random-walk-spline --out " + quoted(dir_ / "fit.json"));
  EXPECT_EQ(bias.status, 1);
  EXPECT_NE(bias.err.find("--out: cannot write '" + (dir_ / "fit_gyroscope_bias.json").string() + "': it is a directory"),
            std::string::npos)
      << bias.err;
  fs::remove(dir_ / "fit_gyroscope_bias.json");
  // Two options naming one file.
  const ToolRun same = run("fit --poses " + missing_input + " --out " + quoted(dir_ / "x.json") + " --report-json " +
                           quoted(dir_ / "." / "x.json"));
  EXPECT_EQ(same.status, 1);
  EXPECT_NE(same.err.find("the same file as --out"), std::string::npos) << same.err;
  // Directory outputs: simulate --out-dir, demo --plot (a file there is refused; a missing one is created).
  const ToolRun simulate = run("simulate --spline " + missing_input + " --out-dir " + quoted(dir_ / "a-file"));
  EXPECT_EQ(simulate.status, 1);
  EXPECT_NE(simulate.err.find("--out-dir: cannot write '" + (dir_ / "a-file").string() + "': it is not a directory"),
            std::string::npos)
      << simulate.err;
  const ToolRun below_file = run("simulate --out-dir " + quoted(dir_ / "a-file" / "sim"));
  EXPECT_EQ(below_file.status, 1);
  EXPECT_NE(below_file.err.find("'" + (dir_ / "a-file").string() + "' is not a directory"), std::string::npos)
      << below_file.err;
  const auto demo_start = std::chrono::steady_clock::now();
  const ToolRun demo = run("demo --plot " + quoted(dir_ / "a-file"));
  EXPECT_EQ(demo.status, 1);
  EXPECT_NE(demo.err.find("--plot: cannot write '" + (dir_ / "a-file").string() + "': it is not a directory"),
            std::string::npos)
      << demo.err;
  EXPECT_EQ(demo.out, "");
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - demo_start).count(), 5.0)
      << "refused only after the fits";
  fs::create_directories(dir_ / "plots" / "gyroscope.png");  // a figure's path taken by a directory
  const ToolRun figure = run("demo --plot " + quoted(dir_ / "plots"));
  EXPECT_EQ(figure.status, 1);
  EXPECT_NE(figure.err.find("--plot: cannot write '" + (dir_ / "plots" / "gyroscope.png").string()), std::string::npos)
      << figure.err;
  EXPECT_EQ(files_below(dir_ / "plots"), std::set<std::string>{});
  EXPECT_EQ(test::read_text(dir_ / "a-file"), "x");
}

// Only an unprivileged user can be refused a directory by its mode (root may write anywhere).
TEST_F(Outputs, ADirectoryWithoutWritePermissionIsRefused) {
  if (::geteuid() == 0) GTEST_SKIP() << "running as root: every directory is writable";
  fs::create_directories(dir_ / "locked");
  fs::permissions(dir_ / "locked", fs::perms::owner_read | fs::perms::owner_exec);
  const ToolRun r = run("eval " + quoted(example_spline()) + " --rate 10 --out " + quoted(dir_ / "locked" / "o.csv"));
  fs::permissions(dir_ / "locked", fs::perms::owner_all);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("--out: cannot write '" + (dir_ / "locked" / "o.csv").string() + "': cannot create files in"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "locked" / "o.csv"));
}

// ---- SIGINT and SIGTERM leave no temporary file ----

// eval at 1 MHz over the example's 10 s would write 10^7 rows (gigabytes): it is still writing
// when the signal comes. The tool must remove its temporary and end by the signal itself.
TEST_F(Outputs, ASignalLeavesNoTemporaryFileAndEndsTheRunWithThatSignal) {
  for (const int signal_number : {SIGTERM, SIGINT}) {
    SCOPED_TRACE(signal_number);
    const fs::path out = dir_ / "big.csv";
    const pid_t pid = start({"eval", example_spline().string(), "--rate", "1e6", "--out", out.string()});
    ASSERT_GT(pid, 0);
    fs::path temporary = out;
    temporary += ".tmp-" + std::to_string(pid);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    std::error_code error;
    while (!(fs::exists(temporary, error) && fs::file_size(temporary, error) > 0) &&
           std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    const bool writing = fs::exists(temporary, error);
    ::kill(pid, writing ? signal_number : SIGKILL);
    const int status = wait_for(pid);
    ASSERT_TRUE(writing) << "no temporary " << temporary << " within 30 s";
    ASSERT_TRUE(WIFSIGNALED(status)) << "exit status " << WEXITSTATUS(status);
    EXPECT_EQ(WTERMSIG(status), signal_number);
    EXPECT_FALSE(fs::exists(temporary));
    EXPECT_FALSE(fs::exists(out));
  }
}

// ---- all of a run's files or none ----

TEST_F(Outputs, SimulateWritesAllOfItsFilesOrNone) {
  const fs::path out = dir_ / "sim";
  const std::vector<std::string> simulate = {"simulate", "--quiet", "--trajectory", "drone", "--duration", "2",
                                             "--out-dir", out.string()};
  // One output path is a directory: refused before the simulation, nothing created.
  fs::create_directories(out / "poses_tum.txt");
  EXPECT_EQ(run("simulate --quiet --duration 2 --out-dir " + quoted(out)).status, 1);
  EXPECT_NE(read_text(dir_ / "stderr").find("--out-dir: cannot write '" + (out / "poses_tum.txt").string() +
                                            "': it is a directory"),
            std::string::npos)
      << read_text(dir_ / "stderr");
  EXPECT_EQ(files_below(out), std::set<std::string>{});
  EXPECT_FALSE(fs::exists(out / "imu0"));
  fs::remove_all(out);

  // A complete set, then a run whose third file cannot be staged (a directory where its temporary
  // goes, made in the child with the pid the tool will use): the first set stays as it was, and the
  // temporaries already staged are gone.
  ASSERT_EQ(WEXITSTATUS(wait_for(start(simulate))), 0) << read_text(dir_ / "stderr");
  const std::set<std::string> expected(kSimulatedFiles.begin(), kSimulatedFiles.end());
  ASSERT_EQ(files_below(out), expected);
  std::vector<std::string> first;
  for (const std::string& f : kSimulatedFiles) first.push_back(read_text(out / f));
  std::vector<std::string> reseeded = simulate;
  reseeded.insert(reseeded.end(), {"--seed", "2"});
  const int status = wait_for(start(reseeded, [&](pid_t pid) {
    fs::create_directory(out / ("poses_tum.txt.tmp-" + std::to_string(pid)));
  }));
  EXPECT_EQ(WEXITSTATUS(status), 1);
  EXPECT_NE(read_text(dir_ / "stderr").find("poses_tum.txt.tmp-"), std::string::npos) << read_text(dir_ / "stderr");
  EXPECT_EQ(files_below(out), expected);  // no temporary left
  for (std::size_t i = 0; i < kSimulatedFiles.size(); ++i) {
    EXPECT_EQ(read_text(out / kSimulatedFiles[i]), first[i]) << kSimulatedFiles[i];
  }
  // The same run without the obstacle writes the other seed's files.
  ASSERT_EQ(WEXITSTATUS(wait_for(start(reseeded))), 0) << read_text(dir_ / "stderr");
  EXPECT_NE(read_text(out / "poses_tum.txt"), first[2]);
}

// The issue's case: a report that cannot be written used to leave the spline written anyway.
TEST_F(Outputs, FitWritesTheSplineAndTheReportTogether) {
  const fs::path spline = dir_ / "fit.json", report = dir_ / "report.json";
  const std::vector<std::string> fit = {"fit", "--quiet", "--poses", poses().string(), "--out", spline.string(),
                                        "--report-json", report.string()};
  const int status = wait_for(start(fit, [&](pid_t pid) {
    fs::create_directory(dir_ / ("report.json.tmp-" + std::to_string(pid)));
  }));
  EXPECT_EQ(WEXITSTATUS(status), 1);
  EXPECT_FALSE(fs::exists(spline));
  EXPECT_FALSE(fs::exists(report));
  for (const std::string& name : files_below(dir_)) EXPECT_EQ(name.find(".tmp-"), std::string::npos) << name;
  ASSERT_EQ(WEXITSTATUS(wait_for(start(fit))), 0) << read_text(dir_ / "stderr");
  EXPECT_TRUE(fs::exists(spline));
  EXPECT_TRUE(fs::exists(report));
}

// ---- an existing file keeps its mode; a symbolic link is kept and its target replaced ----

TEST_F(Outputs, AnExistingFileKeepsItsModeAndALinkItsTarget) {
  const std::string eval = "eval " + quoted(example_spline()) + " --rate 10";
  const ToolRun expected = run(eval);
  ASSERT_EQ(expected.status, 0) << expected.err;
  for (const fs::perms mode : {fs::perms::owner_read | fs::perms::owner_write,
                               fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read}) {
    const fs::path out = dir_ / "private.csv";
    test::write_text(out, "old");
    fs::permissions(out, mode);
    ASSERT_EQ(run(eval + " --out " + quoted(out)).status, 0);
    EXPECT_EQ(fs::status(out).permissions(), mode);
    EXPECT_EQ(read_text(out), expected.out);
  }
  // A relative link into another directory, and a link to a file that does not exist yet.
  fs::create_directories(dir_ / "data");
  test::write_text(dir_ / "data" / "target.csv", "old");
  fs::permissions(dir_ / "data" / "target.csv", fs::perms::owner_read | fs::perms::owner_write);
  fs::create_symlink("data/target.csv", dir_ / "link.csv");
  fs::create_symlink("data/new.csv", dir_ / "dangling.csv");
  for (const std::string link : {"link.csv", "dangling.csv"}) {
    SCOPED_TRACE(link);
    const fs::path target = dir_ / fs::read_symlink(dir_ / link);
    ASSERT_EQ(run(eval + " --out " + quoted(dir_ / link)).status, 0) << read_text(dir_ / "stderr");
    EXPECT_TRUE(fs::is_symlink(dir_ / link));
    EXPECT_EQ(dir_ / fs::read_symlink(dir_ / link), target);
    EXPECT_EQ(read_text(target), expected.out);
  }
  EXPECT_EQ(fs::status(dir_ / "data" / "target.csv").permissions(), fs::perms::owner_read | fs::perms::owner_write);
  EXPECT_EQ(files_below(dir_ / "data"), (std::set<std::string>{"new.csv", "target.csv"}));  // no temporaries
  // What --help says about it.
  for (const std::string command : {"eval --help", "fit --help"}) {
    const ToolRun help = run(command);
    EXPECT_NE(help.out.find("a symbolic link is kept and the file it points to is replaced"), std::string::npos)
        << command;
    EXPECT_NE(help.out.find("an existing file keeps its permission mode"), std::string::npos) << command;
  }
}

// ---- --help shows the true defaults ----

// The tool's defaults are the library's: FitOptions{}, ImuFitOptions{}, SmoothnessPrior{}.
TEST_F(Outputs, FitHelpShowsTheLibrarysDefaults) {
  const ToolRun r = run("fit --help");
  ASSERT_EQ(r.status, 0);
  const std::string& help = r.out;
  const FitOptions fit;
  const ImuFitOptions imu;
  const SmoothnessPrior prior;
  EXPECT_EQ(shown_default(help, "--model"), to_name(fit.model));
  EXPECT_EQ(shown_number(help, "--order"), fit.order);
  EXPECT_DOUBLE_EQ(shown_number(help, "--position-sigma"), fit.pose_noise.position_sigma_m);
  EXPECT_DOUBLE_EQ(shown_number(help, "--rotation-sigma"), fit.pose_noise.rotation_sigma_rad);
  EXPECT_EQ(shown_default(help, "--estimate-biases"), on_off(imu.estimate_gyroscope_bias));
  EXPECT_EQ(imu.estimate_gyroscope_bias, imu.estimate_accelerometer_bias);  // one switch for both
  EXPECT_EQ(shown_default(help, "--estimate-gravity"), on_off(imu.estimate_gravity));
  EXPECT_EQ(shown_default(help, "--estimate-time-offset"), on_off(imu.estimate_time_offset));
  EXPECT_EQ(shown_default(help, "--estimate-noise"), on_off(fit.estimate_noise));
  EXPECT_EQ(shown_default(help, "--bridge-gaps"), on_off(fit.bridge_gaps));
  EXPECT_EQ(shown_default(help, "--knot-spacing"), fit.knot_spacing_ns ? std::to_string(*fit.knot_spacing_ns) : "auto");
  EXPECT_DOUBLE_EQ(shown_number(help, "--max-time-offset"), imu.max_time_offset_s);
  std::ostringstream gravity;
  gravity << "[" << imu.gravity.x() << "," << imu.gravity.y() << "," << imu.gravity.z() << "]";
  EXPECT_EQ(shown_default(help, "--gravity"), gravity.str());
  EXPECT_EQ(shown_default(help, "--bias-model"), to_name(imu.bias_model));
  EXPECT_DOUBLE_EQ(shown_number(help, "--bias-knot-spacing"), ns_to_seconds(imu.bias_knot_spacing_ns));
  EXPECT_EQ(shown_default(help, "--smoothness"),
            !fit.smoothness ? "none" : fit.smoothness->derivative == 2 ? "acceleration" : "jerk");
  std::ostringstream densities;
  densities << "[" << prior.rotation_density << "," << prior.position_density << "]";
  EXPECT_EQ(shown_default(help, "--smoothness-density"), densities.str());
  EXPECT_EQ(shown_default(help, "--loss"), to_name(fit.loss));
  EXPECT_DOUBLE_EQ(shown_number(help, "--loss-scale"), fit.loss_scale);
  EXPECT_EQ(shown_default(help, "--jacobians"), to_name(fit.jacobians));
  EXPECT_EQ(shown_default(help, "--residual-blocks"), to_name(fit.residual_blocks));
  EXPECT_EQ(shown_number(help, "--threads"), fit.threads);
  EXPECT_EQ(shown_number(help, "--max-iterations"), fit.max_iterations);
  EXPECT_EQ(shown_default(help, "--duplicates"), to_name(fit.duplicates));
}

// No subcommand's help shows CLI11's "{false}" after a flag (which reads as "default off"), and
// every flag with a --no- form shows its default.
TEST_F(Outputs, NoHelpShowsAFlagValueAndEverySwitchItsDefault) {
  int switches = 0;
  for (const std::string command : {"eval", "info", "simulate", "fit", "demo"}) {
    const ToolRun r = run(command + " --help");
    ASSERT_EQ(r.status, 0) << command;
    EXPECT_FALSE(std::regex_search(r.out, std::regex(R"(\n  --[a-z-]+\{)"))) << command << "\n" << r.out;
    EXPECT_FALSE(std::regex_search(r.out, std::regex(R"(,--no-[a-z-]+\{)"))) << command << "\n" << r.out;
    const std::regex with_no(R"(\n  (--[a-z-]+),--no-[a-z-]+(=\S+)?)");
    for (std::sregex_iterator m(r.out.begin(), r.out.end(), with_no), end; m != end; ++m) {
      ++switches;
      const std::string shown = (*m)[2];
      EXPECT_TRUE(shown == "=on" || shown == "=off") << command << " " << (*m)[1] << ": '" << shown << "'";
    }
  }
  EXPECT_GE(switches, 4);  // fit's estimate-biases, -gravity, -time-offset, -noise
}

// ---- exit status: 2 for usage errors, 1 for input errors; messages name options ----

// What a message must not contain: C++ scopes, enumerators (kSkipRow), option structs or fields.
const std::regex kCppIdentifier(R"(::|\bk[A-Z][A-Za-z]+\b|FitOptions|PoseNoise|SmoothnessPrior|pose_noise\.|\b[a-z]+_[a-z_]+ = )");

TEST_F(Outputs, UsageErrorsExitTwoAndInputErrorsOneInEverySubcommand) {
  const std::string spline = quoted(example_spline()), missing = quoted(dir_ / "none.json");
  const std::string fit = "fit --poses " + quoted(poses()) + " --out " + quoted(dir_ / "o.json") + " ";
  const std::string simulate = "simulate --out-dir " + quoted(dir_ / "sim") + " ";
  struct Case {
    std::string arguments;
    int status;
    std::string fragment;  // the option or file the message must name
  };
  std::vector<Case> cases = {
      {"frobnicate", 2, "A subcommand is required"},
      {"eval " + spline + " --rate 0", 2, "--rate: 0 is invalid"},
      {"eval " + spline + " --rate 1e300", 2, "--rate: 1e300 is invalid"},
      {"eval " + spline + " --rate ten", 2, "--rate"},
      {"eval " + spline + " --format xml", 2, "--format"},
      {"eval " + spline + " --frame up", 2, "--frame"},
      {"eval " + spline + " --rate 1 --bogus", 2, "--bogus"},
      {"eval " + spline + " --rate 1 --format tum --frame body", 2, "--frame"},
      {"eval " + missing + " --rate 1", 1, "none.json"},
      {"eval " + spline + " --times " + missing, 1, "none.json"},
      {"info " + spline + " --samples-per-knot 0", 2, "--samples-per-knot: 0 is invalid"},
      {"info " + spline + " --samples-per-knot 1.5", 2, "--samples-per-knot: '1.5' is not an integer"},
      {"info " + spline + " --samples-per-knot 99999999999999999999", 2, "--samples-per-knot: 99999999999999999999"},
      {"info " + spline + " --bogus", 2, "--bogus"},
      {"info " + missing, 1, "none.json"},
      {simulate + "--seed -1", 2, "--seed: -1 is invalid"},
      {simulate + "--seed 99999999999999999999", 2, "--seed: 99999999999999999999 is invalid"},
      {simulate + "--duration 1e7", 2, "--duration: 1e7 is invalid; it must be at most"},
      {simulate + "--truth-knot-spacing 1e-12", 2, "--truth-knot-spacing: 1e-12 is invalid; it must be at least"},
      {simulate + "--truth-knot-spacing 1e20", 2, "--truth-knot-spacing: 1e20 is invalid; it must be at most"},
      {simulate + "--imu-rate 2e9", 2, "--imu-rate: 2e9 is invalid; it must be at most"},
      {simulate + "--pose-rate 0", 2, "--pose-rate: 0 is invalid"},
      {simulate + "--gravity 0,nan,0", 2, "--gravity: nan is invalid"},
      {simulate + "--gyro-bias 1,2", 2, "--gyro-bias"},
      {simulate + "--start-ns soon", 2, "--start-ns"},
      {simulate + "--position-sigma -1", 2, "--position-sigma: -1 is invalid"},
      {simulate + "--trajectory boat", 2, "--trajectory"},
      {simulate + "--bogus", 2, "--bogus"},
      {simulate + "--imu-noise " + missing, 1, "none.json"},
      {simulate + "--spline " + missing, 1, "none.json"},
      {fit + "--order 99999999999999999999", 2, "--order: 99999999999999999999 is invalid"},
      {fit + "--threads 99999999999999999999", 2, "--threads: 99999999999999999999 is invalid"},
      {fit + "--max-iterations -1", 2, "--max-iterations: -1 is invalid"},
      {fit + "--bias-knot-spacing 1e-12", 2, "--bias-knot-spacing: 1e-12 is invalid"},
      {fit + "--from 1e20", 2, "--from: 1e20 is invalid; it must be at most"},
      {fit + "--duration 1e20", 2, "--duration: 1e20 is invalid; it must be at most"},
      {fit + "--duration 1e-12", 2, "--duration: 1e-12 is invalid; it must be at least"},
      {fit + "--gravity 0,0,inf", 2, "--gravity: inf is invalid"},
      {fit + "--imu " + missing + " --imu-noise " + missing + " --gravity 0,0,0", 2, "--gravity: 0,0,0 is invalid"},
      {fit + "--imu-noise-scale 1", 2, "--imu-noise-scale"},
      {fit + "--estimate-biases=maybe", 2, "--estimate-biases"},
      {fit + "--smoothness-density 1,-1", 2, "--smoothness-density: -1 is invalid"},
      {fit + "--bogus", 2, "--bogus"},
      {"fit --poses " + missing + " --out " + quoted(dir_ / "o.json"), 1, "none.json"},
      {"demo --duration 1e7", 2, "--duration: 1e7 is invalid; it must be at most"},
      {"demo --knot-spacing 1e-12", 2, "--knot-spacing: 1e-12 is invalid"},
      {"demo --truth-knot-spacing 1e20", 2, "--truth-knot-spacing: 1e20 is invalid"},
      {"demo --pose-rate 2e9", 2, "--pose-rate: 2e9 is invalid"},
      {"demo --threads 0", 2, "--threads: 0 is invalid"},
      {"demo --seed 99999999999999999999", 2, "--seed: 99999999999999999999 is invalid"},
      {"demo --bogus", 2, "--bogus"},
  };
  // An order that cannot carry the jerk prior (built only when order 3 is compiled).
  if (kMinFitOrder <= 3) cases.push_back({fit + "--order 3 --smoothness jerk", 2, "--smoothness jerk"});
  for (const Case& c : cases) {
    const ToolRun r = run(c.arguments);
    EXPECT_EQ(r.status, c.status) << c.arguments << "\n" << r.err;
    EXPECT_NE(r.err.find(c.fragment), std::string::npos) << c.arguments << "\nstderr: " << r.err << "\nlacks: " << c.fragment;
    EXPECT_FALSE(std::regex_search(r.err, kCppIdentifier)) << c.arguments << "\nnames C++: " << r.err;
    if (c.status == 2) EXPECT_NE(r.err.find("Run with --help"), std::string::npos) << c.arguments;
    EXPECT_FALSE(fs::exists(dir_ / "o.json")) << c.arguments;
    EXPECT_FALSE(fs::exists(dir_ / "sim")) << c.arguments;
  }
}

}  // namespace
}  // namespace liespline
