// End-to-end tests of the `liespline` tool: the built binary (LIESPLINE_CLI_PATH) runs on spline
// files written by the library; its CSV must match the library's evaluation exactly.

#include <sys/wait.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "liespline/io/spline_io.hpp"
#include "liespline/io/tum.hpp"
#include "liespline/io/visit_spline.hpp"
#include "liespline/spline/pose_kinematics.hpp"
#include "test_support/cli_fixture.hpp"
#include "test_support/manifold_fd.hpp"

namespace liespline {
namespace {

namespace fs = std::filesystem;
using test::read_text;
using test::split;
using test::ToolRun;

// %.17g, the tool's documented number format.
std::string g17(double x) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", x);
  return buffer;
}

using Cli = test::CliTest;

// A spline with a 1.25 s interval [1000, 1000 + 1.25e9] ns: order 4, 8 control points.
constexpr TimeNs kT0 = 1000, kDt = 250'000'000;

std::vector<SO3d> random_rotations(std::mt19937& rng, int n) {
  std::vector<SO3d> r;
  for (int m = 0; m < n; ++m) r.push_back(test::random_element<SO3d>(rng, 0.8));
  return r;
}

template <class Vector>
std::vector<Vector> random_vectors(std::mt19937& rng, int n) {
  std::vector<Vector> v;
  for (int m = 0; m < n; ++m) v.push_back(test::random_vector<Vector>(rng, 3.0));
  return v;
}

// Times strictly inside the interval plus both ends.
std::vector<TimeNs> sample_times(std::mt19937& rng, TimeNs t_min, TimeNs t_max) {
  std::uniform_int_distribution<TimeNs> uniform(t_min + 1, t_max - 1);
  std::vector<TimeNs> times = {t_min, t_max};
  for (int i = 0; i < 20; ++i) times.push_back(uniform(rng));
  times.push_back(t_min + kDt);  // a knot
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end()), times.end());
  return times;
}

std::string times_text(const std::vector<TimeNs>& times) {
  std::string text;
  for (TimeNs t : times) text += std::to_string(t) + "\n";
  return text;
}

using Values = std::vector<std::pair<std::string, Eigen::VectorXd>>;  // column group → values

// Runs eval at `times` and checks the header, every field's format and every value against
// `expected(t)`, which lists the columns in order.
void expect_csv(const ToolRun& run, const std::string& header, const std::vector<TimeNs>& times,
                const std::function<Eigen::VectorXd(TimeNs)>& expected) {
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_EQ(run.err, "");
  const std::vector<std::string> lines = split(run.out, '\n');
  ASSERT_EQ(lines.size(), times.size() + 1);
  EXPECT_EQ(lines[0], header);
  const std::size_t columns = split(header, ',').size();
  for (std::size_t r = 0; r < times.size(); ++r) {
    const std::vector<std::string> fields = split(lines[r + 1], ',');
    ASSERT_EQ(fields.size(), columns) << "row " << r;
    EXPECT_EQ(fields[0], std::to_string(times[r]));
    const Eigen::VectorXd values = expected(times[r]);
    ASSERT_EQ(static_cast<std::size_t>(values.size()) + 1, columns);
    for (std::size_t c = 1; c < columns; ++c) {
      const double library = values(static_cast<Eigen::Index>(c - 1));
      EXPECT_EQ(fields[c], g17(library)) << "row " << r << " column " << c;  // 17 significant digits
      EXPECT_EQ(std::strtod(fields[c].c_str(), nullptr), library);          // and reads back exactly
    }
  }
}

template <int N>
Eigen::VectorXd concat(const std::array<Eigen::VectorXd, N>& parts) {
  Eigen::Index size = 0;
  for (const auto& p : parts) size += p.size();
  Eigen::VectorXd all(size);
  Eigen::Index at = 0;
  for (const auto& p : parts) {
    all.segment(at, p.size()) = p;
    at += p.size();
  }
  return all;
}

TEST_F(Cli, So3ColumnsAndValues) {
  std::mt19937 rng(1);
  const UniformSpline<SO3d, 4> spline(kT0, kDt, random_rotations(rng, 8));
  const auto times = sample_times(rng, spline.t_min_ns(), spline.t_max_ns());
  const ToolRun r = run("eval '" + save(spline, "so3.json").string() + "' --times '" +
                    file("t.txt", times_text(times)).string() + "'");
  expect_csv(r, "t_ns,qx,qy,qz,qw,wx,wy,wz,dwx,dwy,dwz,ddwx,ddwy,ddwz", times, [&](TimeNs t) {
    const auto s = spline.evaluate<kJerk>(t);
    return concat<4>({s.value.parameters(), s.body_velocity, s.body_acceleration, s.body_jerk});
  });
}

TEST_F(Cli, Se3ColumnsAndValues) {
  std::mt19937 rng(2);
  std::vector<SE3d> points;
  for (int m = 0; m < 8; ++m) points.push_back(test::random_se3<double>(rng));
  const UniformSpline<SE3d, 5> spline(kT0, kDt, points);
  const auto times = sample_times(rng, spline.t_min_ns(), spline.t_max_ns());
  const ToolRun r = run("eval '" + save(spline, "se3.json").string() + "' --times '" +
                    file("t.txt", times_text(times)).string() + "'");
  expect_csv(r,
             "t_ns,qx,qy,qz,qw,tx,ty,tz,xi_vx,xi_vy,xi_vz,xi_wx,xi_wy,xi_wz,dxi_vx,dxi_vy,dxi_vz,dxi_wx,dxi_wy,"
             "dxi_wz,ddxi_vx,ddxi_vy,ddxi_vz,ddxi_wx,ddxi_wy,ddxi_wz",
             times, [&](TimeNs t) {
               const auto s = spline.evaluate<kJerk>(t);
               return concat<4>({s.value.parameters(), s.body_velocity, s.body_acceleration, s.body_jerk});
             });
}

TEST_F(Cli, R3xSo3ColumnsAndValues) {
  std::mt19937 rng(3);
  const SplitSpline<4> spline(kT0, kDt, random_rotations(rng, 8), random_vectors<Eigen::Vector3d>(rng, 8));
  const auto times = sample_times(rng, spline.t_min_ns(), spline.t_max_ns());
  const ToolRun r = run("eval '" + save(spline, "split.json").string() + "' --times '" +
                    file("t.txt", times_text(times)).string() + "'");
  expect_csv(r,
             "t_ns,qx,qy,qz,qw,tx,ty,tz,wx,wy,wz,vx,vy,vz,dwx,dwy,dwz,ax,ay,az,ddwx,ddwy,ddwz,jx,jy,jz", times,
             [&](TimeNs t) {
               const auto k = pose_kinematics<kJerk>(spline, t);  // body angular, world linear
               return concat<8>({k.rotation.parameters(), k.position, k.body_angular_velocity,
                                 k.world_linear_velocity, k.body_angular_acceleration,
                                 k.world_linear_acceleration, k.body_angular_jerk, k.world_linear_jerk});
             });
}

TEST_F(Cli, RnColumnsAndValuesForSeveralDims) {
  std::mt19937 rng(4);
  const UniformSpline<Rnd<2>, 3> r2(kT0, kDt, std::vector<Rnd<2>>(8, Rnd<2>(Eigen::Vector2d(1, 2))));
  std::vector<Rnd<5>> points;
  for (const auto& v : random_vectors<Eigen::Matrix<double, 5, 1>>(rng, 9)) points.emplace_back(v);
  const UniformSpline<Rnd<5>, 8> r5(kT0, kDt, points);
  const auto check = [&](const auto& spline, const std::string& header) {
    const auto times = sample_times(rng, spline.t_min_ns(), spline.t_max_ns());
    const ToolRun r = run("eval '" + save(spline, "rn.json").string() + "' --times '" +
                      file("t.txt", times_text(times)).string() + "'");
    expect_csv(r, header, times, [&](TimeNs t) {
      const auto s = spline.template evaluate<kJerk>(t);
      return concat<4>({s.value.vector(), s.body_velocity, s.body_acceleration, s.body_jerk});
    });
  };
  check(r2, "t_ns,p1,p2,v1,v2,a1,a2,j1,j2");
  check(r5, "t_ns,p1,p2,p3,p4,p5,v1,v2,v3,v4,v5,a1,a2,a3,a4,a5,j1,j2,j3,j4,j5");
}

// --rate HZ: t_i = t_min + i·round(1e9/HZ) for t_i ≤ t_max.
std::vector<TimeNs> documented_grid(TimeNs t_min, TimeNs t_max, double hz) {
  const auto period = static_cast<TimeNs>(std::llround(1e9 / hz));
  std::vector<TimeNs> grid;
  for (TimeNs t = t_min; t <= t_max; t += period) grid.push_back(t);
  return grid;
}

TEST_F(Cli, RateGridIsExactIntegerNanoseconds) {
  std::mt19937 rng(5);
  const UniformSpline<SO3d, 4> spline(kT0, kDt, random_rotations(rng, 8));
  const fs::path path = save(spline, "so3.json");
  for (const double hz : {4.0, 3.0, 7.0, 1000.0, 0.5}) {
    SCOPED_TRACE(hz);
    const ToolRun r = run("eval '" + path.string() + "' --rate " + g17(hz));
    const auto grid = documented_grid(spline.t_min_ns(), spline.t_max_ns(), hz);
    expect_csv(r, "t_ns,qx,qy,qz,qw,wx,wy,wz,dwx,dwy,dwz,ddwx,ddwy,ddwz", grid, [&](TimeNs t) {
      const auto s = spline.evaluate<kJerk>(t);
      return concat<4>({s.value.parameters(), s.body_velocity, s.body_acceleration, s.body_jerk});
    });
    // 4 Hz and 1000 Hz divide the 1.25 s interval: t_max is the last row. 3 and 7 Hz do not.
    const bool on_grid = hz == 4.0 || hz == 1000.0;
    EXPECT_EQ(grid.back() == spline.t_max_ns(), on_grid);
  }
  // 3 Hz: period 333333333 ns, rows at 0, 1, 2, 3 periods.
  EXPECT_EQ(split(run("eval '" + path.string() + "' --rate 3").out, '\n').size(), 5u);
}

TEST_F(Cli, OutFileEqualsStdoutAndIsWrittenOnlyOnSuccess) {
  std::mt19937 rng(6);
  const UniformSpline<SO3d, 4> spline(kT0, kDt, random_rotations(rng, 8));
  const fs::path path = save(spline, "so3.json");
  const ToolRun to_stdout = run("eval '" + path.string() + "' --rate 100");
  const ToolRun to_file = run("eval '" + path.string() + "' --rate 100 --out '" + (dir_ / "o.csv").string() + "'");
  ASSERT_EQ(to_file.status, 0) << to_file.err;
  EXPECT_EQ(to_file.out, "");
  EXPECT_EQ(read_text(dir_ / "o.csv"), to_stdout.out);
  const fs::path bad = file("bad.txt", std::to_string(spline.t_max_ns() + 1) + "\n");
  const ToolRun failed = run("eval '" + path.string() + "' --times '" + bad.string() + "' --out '" +
                         (dir_ / "p.csv").string() + "'");
  EXPECT_EQ(failed.status, 1);
  EXPECT_FALSE(fs::exists(dir_ / "p.csv"));
  for (const auto& entry : fs::directory_iterator(dir_)) {
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path();
  }
}

TEST_F(Cli, TimesFileErrorsNameFileAndLine) {
  std::mt19937 rng(7);
  const UniformSpline<SO3d, 4> spline(kT0, kDt, random_rotations(rng, 8));
  const std::string path = save(spline, "so3.json").string();
  const std::string t_min = std::to_string(spline.t_min_ns()), t_max = std::to_string(spline.t_max_ns());
  const std::string ok = std::to_string(spline.t_min_ns() + 10);
  const auto expect_rejected = [&](const std::string& content, const std::vector<std::string>& fragments) {
    const fs::path times = file("times.txt", content);
    const ToolRun r = run("eval '" + path + "' --times '" + times.string() + "'");
    EXPECT_EQ(r.status, 1) << content;
    EXPECT_EQ(r.out, "") << "nothing may be written before every time is checked";
    for (const std::string& fragment : fragments) {
      EXPECT_NE(r.err.find(fragment), std::string::npos) << "stderr: " << r.err << "\nlacks: " << fragment;
    }
  };
  expect_rejected(t_min + "\n" + ok + "\n12.5\n", {"times.txt:3: '12.5' is not an integer timestamp in ns"});
  expect_rejected(t_min + "\nabc\n", {"times.txt:2: 'abc' is not an integer"});
  expect_rejected(t_min + "\n\n" + ok + "\n", {"times.txt:2: blank line"});
  expect_rejected(ok + "\n" + t_min + "\n", {"times.txt:2: " + t_min + " ns is not after " + ok + " ns on line 1",
                                              "strictly increasing"});
  expect_rejected(t_min + "\n" + t_min + "\n", {"times.txt:2:", "strictly increasing"});
  expect_rejected(t_min + "\n99999999999999999999\n", {"times.txt:2: '99999999999999999999' does not fit in int64"});
  expect_rejected(t_min + "\n" + std::to_string(spline.t_max_ns() + 1) + "\n" + std::to_string(spline.t_max_ns() + 2) + "\n",
                  {"times.txt:2: time " + std::to_string(spline.t_max_ns() + 1) + " ns is outside the valid interval [" +
                       t_min + ", " + t_max + "] ns", "2 of 3 times are outside"});
  expect_rejected("", {"times.txt: no timestamps"});
  // Surrounding whitespace and CRLF line ends are accepted.
  const ToolRun tolerant = run("eval '" + path + "' --times '" + file("ws.txt", "  " + t_min + "\t\r\n" + ok + "\r\n").string() + "'");
  EXPECT_EQ(tolerant.status, 0) << tolerant.err;
  EXPECT_EQ(split(tolerant.out, '\n').size(), 3u);
}

TEST_F(Cli, InputErrorsExitOneWithAMessage) {
  const ToolRun missing = run("eval '" + (dir_ / "none.json").string() + "' --rate 10");
  EXPECT_EQ(missing.status, 1);
  EXPECT_NE(missing.err.find("cannot open spline file"), std::string::npos) << missing.err;
  const fs::path bad = file("bad.json", "{\"format\": \"liespline-spline/1\", \"group\": \"SO4\"}");
  const ToolRun unknown = run("eval '" + bad.string() + "' --rate 10");
  EXPECT_EQ(unknown.status, 1);
  EXPECT_NE(unknown.err.find(bad.string() + ": unknown group \"SO4\""), std::string::npos) << unknown.err;
  std::mt19937 rng(8);
  const fs::path ok = save(UniformSpline<SO3d, 4>(kT0, kDt, random_rotations(rng, 8)), "so3.json");
  for (const std::string rate : {"0", "-3", "nan", "3e9"}) {
    const ToolRun r = run("eval '" + ok.string() + "' --rate " + rate);
    EXPECT_EQ(r.status, 2) << rate;  // a bad option value is a usage error
    EXPECT_NE(r.err.find("--rate: " + rate), std::string::npos) << r.err;
    EXPECT_EQ(r.out, "");
  }
}

TEST_F(Cli, UsageErrorsExitTwoAndVersionZero) {
  std::mt19937 rng(9);
  const fs::path ok = save(UniformSpline<SO3d, 4>(kT0, kDt, random_rotations(rng, 8)), "so3.json");
  EXPECT_EQ(run("").status, 2);
  EXPECT_EQ(run("frobnicate").status, 2);
  EXPECT_EQ(run("eval '" + ok.string() + "'").status, 2);  // neither --times nor --rate
  EXPECT_EQ(run("eval '" + ok.string() + "' --rate 3 --times x").status, 2);
  EXPECT_EQ(run("eval '" + ok.string() + "' --rate abc").status, 2);
  const ToolRun version = run("--version");
  EXPECT_EQ(version.status, 0);
  EXPECT_EQ(version.out, std::string("liespline ") + LIESPLINE_VERSION + "\n");
  const ToolRun help = run("eval --help");
  EXPECT_EQ(help.status, 0);
  EXPECT_NE(help.out.find("strictly increasing"), std::string::npos);
  EXPECT_NE(help.out.find("round(1e9/HZ)"), std::string::npos);
}

// ---- eval --format tum ----

TEST_F(Cli, TumFormatWritesTheLibrarysPosesExactly) {
  std::mt19937 rng(10);
  std::vector<SE3d> points;
  for (int m = 0; m < 8; ++m) points.push_back(test::random_se3<double>(rng, 1.0));
  const UniformSpline<SE3d, 4> se3(kT0, kDt, points);
  const SplitSpline<5> split_spline(kT0, kDt, random_rotations(rng, 8), random_vectors<Eigen::Vector3d>(rng, 8));
  const auto check = [&](const auto& spline, const std::string& name) {
    SCOPED_TRACE(name);
    const auto times = sample_times(rng, spline.t_min_ns(), spline.t_max_ns());
    const ToolRun r = run("eval '" + save(spline, name).string() + "' --format tum --times '" +
                          file("t.txt", times_text(times)).string() + "'");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(split(r.out, '\n').at(0), "# timestamp tx ty tz qx qy qz qw");
    std::istringstream in(r.out);
    const auto poses = io::read_tum_trajectory(in, "stdout").samples;  // the library's reader
    ASSERT_EQ(poses.size(), times.size());
    for (std::size_t i = 0; i < times.size(); ++i) {
      const auto k = pose_kinematics<kValue>(spline, times[i]);
      EXPECT_EQ(poses[i].t_ns, times[i]);  // seconds with 9 decimals: exact
      EXPECT_EQ(poses[i].position, k.position);
      EXPECT_EQ(poses[i].rotation.parameters(), k.rotation.parameters());
    }
  };
  check(se3, "se3.json");
  check(split_spline, "split.json");
}

TEST_F(Cli, FormatAndFrameErrors) {
  std::mt19937 rng(11);
  const fs::path so3 = save(UniformSpline<SO3d, 4>(kT0, kDt, random_rotations(rng, 8)), "so3.json");
  const fs::path rn =
      save(UniformSpline<Rnd<2>, 3>(kT0, kDt, std::vector<Rnd<2>>(8, Rnd<2>(Eigen::Vector2d(1, 2)))), "rn.json");
  const ToolRun tum_so3 = run("eval '" + so3.string() + "' --rate 10 --format tum");
  EXPECT_EQ(tum_so3.status, 1);
  EXPECT_NE(tum_so3.err.find("--format tum needs a pose spline (group SE3 or R3xSO3); this one is SO3"),
            std::string::npos) << tum_so3.err;
  const ToolRun frame_rn = run("eval '" + rn.string() + "' --rate 10 --frame body");
  EXPECT_EQ(frame_rn.status, 1);
  EXPECT_NE(frame_rn.err.find("an Rn spline has no frame"), std::string::npos) << frame_rn.err;
  EXPECT_EQ(frame_rn.out, "");
  const ToolRun both = run("eval '" + so3.string() + "' --rate 10 --format tum --frame world");
  EXPECT_EQ(both.status, 2);
  EXPECT_NE(both.err.find("cannot be combined with --format tum"), std::string::npos) << both.err;
  EXPECT_EQ(run("eval '" + so3.string() + "' --rate 10 --format xyz").status, 2);
  EXPECT_EQ(run("eval '" + so3.string() + "' --rate 10 --frame sensor").status, 2);
  // Nothing is created when the check fails.
  EXPECT_EQ(run("eval '" + rn.string() + "' --rate 10 --format tum --out '" + (dir_ / "o.txt").string() + "'").status, 1);
  EXPECT_FALSE(fs::exists(dir_ / "o.txt"));
}

// ---- eval --frame body|world ----

// A CSV table: column name → values per row (t_ns kept exactly).
struct Table {
  std::vector<std::string> names;
  std::vector<TimeNs> t;
  std::vector<std::vector<double>> rows;
  Eigen::Vector3d vec(std::size_t row, const std::string& prefix) const {
    Eigen::Vector3d v;
    for (int a = 0; a < 3; ++a) v[a] = rows[row][index(prefix + "xyz"[a])];
    return v;
  }
  SO3d rotation(std::size_t row) const {
    return SO3d::from_parameters(Eigen::Vector4d(rows[row][index("qx")], rows[row][index("qy")],
                                                 rows[row][index("qz")], rows[row][index("qw")]));
  }
  std::size_t index(const std::string& name) const {
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end()) throw std::runtime_error("no column " + name);
    return static_cast<std::size_t>(it - names.begin());
  }
};

Table parse_table(const std::string& csv) {
  Table table;
  const auto lines = split(csv, '\n');
  table.names = split(lines.at(0), ',');
  for (std::size_t r = 1; r < lines.size(); ++r) {
    const auto fields = split(lines[r], ',');
    table.t.push_back(std::stoll(fields.at(0)));
    std::vector<double> row;
    for (const auto& f : fields) row.push_back(std::strtod(f.c_str(), nullptr));
    table.rows.push_back(row);
  }
  return table;
}

// Central differences of the CLI's own columns at rows 3i+1 from rows 3i and 3i+2 (t ± h) check
// every derivative formula of --frame independently of the implementation.
TEST_F(Cli, FrameColumnsAreTimeDerivativesInTheirFrame) {
  std::mt19937 rng(12);
  std::vector<SE3d> points;
  for (int m = 0; m < 8; ++m) points.push_back(test::random_se3<double>(rng, 0.7, 1.0));
  const UniformSpline<SE3d, 5> se3(kT0, kDt, points);
  const SplitSpline<4> split_spline(kT0, kDt, random_rotations(rng, 8), random_vectors<Eigen::Vector3d>(rng, 8));
  constexpr TimeNs kH = 20'000;  // 20 µs
  const double h = ns_to_seconds(kH);
  const auto check = [&](const auto& spline, const std::string& name) {
    SCOPED_TRACE(name);
    std::vector<TimeNs> times;
    std::uniform_int_distribution<TimeNs> uniform(spline.t_min_ns() + kH, spline.t_max_ns() - kH);
    std::vector<TimeNs> centres;
    for (int i = 0; i < 12; ++i) centres.push_back(uniform(rng));
    std::sort(centres.begin(), centres.end());
    for (TimeNs c : centres) times.insert(times.end(), {c - kH, c, c + kH});
    const fs::path path = save(spline, name), t = file("t.txt", times_text(times));
    const ToolRun body_run = run("eval '" + path.string() + "' --frame body --times '" + t.string() + "'");
    const ToolRun world_run = run("eval '" + path.string() + "' --frame world --times '" + t.string() + "'");
    const ToolRun native_run = run("eval '" + path.string() + "' --times '" + t.string() + "'");
    ASSERT_EQ(body_run.status, 0) << body_run.err;
    ASSERT_EQ(world_run.status, 0) << world_run.err;
    const Table body = parse_table(body_run.out), world = parse_table(world_run.out), native = parse_table(native_run.out);
    EXPECT_EQ(split(body_run.out, '\n')[0],
              "t_ns,qx,qy,qz,qw,tx,ty,tz,body_vx,body_vy,body_vz,body_wx,body_wy,body_wz,body_dvx,body_dvy,body_dvz,"
              "body_dwx,body_dwy,body_dwz,body_ddvx,body_ddvy,body_ddvz,body_ddwx,body_ddwy,body_ddwz");
    EXPECT_EQ(world.names.size(), body.names.size());
    const auto expect_near = [](const Eigen::Vector3d& actual, const Eigen::Vector3d& expected, const char* what) {
      EXPECT_LT((actual - expected).norm(), 1e-6 * (1.0 + expected.norm())) << what << "\n" << actual.transpose()
                                                                           << "\n" << expected.transpose();
    };
    for (std::size_t i = 0; i < centres.size(); ++i) {
      const std::size_t a = 3 * i, c = 3 * i + 1, b = 3 * i + 2;
      const auto fd = [&](const Table& table, const std::string& prefix) {
        return Eigen::Vector3d((table.vec(b, prefix) - table.vec(a, prefix)) / (2.0 * h));
      };
      const SO3d R = world.rotation(c);
      const Eigen::Vector3d omega = (world.rotation(a).inverse() * world.rotation(b)).log() / (2.0 * h);
      // world: ṗ, p̈, p⃛ and Rω with its derivatives
      expect_near(world.vec(c, "world_v"), fd(world, "t"), "world v = dp/dt");
      expect_near(world.vec(c, "world_dv"), fd(world, "world_v"), "world dv");
      expect_near(world.vec(c, "world_ddv"), fd(world, "world_dv"), "world ddv");
      expect_near(world.vec(c, "world_w"), R.act(omega), "world w = R w_body");
      expect_near(world.vec(c, "world_dw"), fd(world, "world_w"), "world dw");
      expect_near(world.vec(c, "world_ddw"), fd(world, "world_dw"), "world ddw");
      // body: Rᵀṗ and ω with their derivatives
      expect_near(body.vec(c, "body_v"), R.inverse().act(world.vec(c, "world_v")), "body v = R^T pdot");
      expect_near(body.vec(c, "body_dv"), fd(body, "body_v"), "body dv");
      expect_near(body.vec(c, "body_ddv"), fd(body, "body_dv"), "body ddv");
      expect_near(body.vec(c, "body_w"), omega, "body w");
      expect_near(body.vec(c, "body_dw"), fd(body, "body_w"), "body dw");
      expect_near(body.vec(c, "body_ddw"), fd(body, "body_dw"), "body ddw");
      for (const std::size_t row : {a, c, b}) {
        for (const char* prefix : {"body_", "body_d", "body_dd"}) {
          const std::string level = std::string(prefix).substr(5);  // "", "d", "dd"
          if (native.names.at(8) == "xi_vx") {  // SE3: body = the body twist and its derivatives
            const std::string twist = level + "xi_";
            for (const char* part : {"v", "w"}) {
              const Eigen::Vector3d expected = native.vec(row, twist + part);
              EXPECT_LT((body.vec(row, prefix + std::string(part)) - expected).norm(), 1e-12 * (1 + expected.norm()));
            }
          }
        }
        if (native.names.at(8) == "wx") {  // R3xSO3: world linear = the native columns, exactly
          EXPECT_EQ(world.vec(row, "world_v"), native.vec(row, "v"));
          EXPECT_EQ(world.vec(row, "world_dv"), native.vec(row, "a"));
          EXPECT_EQ(world.vec(row, "world_ddv"), native.vec(row, "j"));
          EXPECT_EQ(body.vec(row, "body_w"), native.vec(row, "w"));
        }
      }
    }
  };
  check(se3, "se3.json");
  check(split_spline, "split.json");
  // SO3: rotation columns only.
  const ToolRun so3 = run("eval '" + save(UniformSpline<SO3d, 4>(kT0, kDt, random_rotations(rng, 8)), "so3.json").string() +
                          "' --rate 4 --frame world");
  ASSERT_EQ(so3.status, 0) << so3.err;
  EXPECT_EQ(split(so3.out, '\n')[0],
            "t_ns,qx,qy,qz,qw,world_wx,world_wy,world_wz,world_dwx,world_dwy,world_dwz,world_ddwx,world_ddwy,world_ddwz");
}

TEST_F(Cli, ShippedExamplesAreCanonicalTenSecondSplinesThatEvaluate) {
  int examples = 0;
  for (const auto& entry : fs::directory_iterator(LIESPLINE_EXAMPLES_DIR)) {
    if (entry.path().extension() != ".json") continue;
    SCOPED_TRACE(entry.path());
    ++examples;
    const io::SplineDescription d = io::read_spline_description(entry.path());
    io::visit_spline(d, [&](const auto& spline) {
      EXPECT_EQ(spline.t_max_ns() - spline.t_min_ns(), 10 * kNanosecondsPerSecond);
      EXPECT_EQ(io::spline_to_json(spline), read_text(entry.path()));  // what save_spline writes
    });
    const ToolRun r = run("eval '" + entry.path().string() + "' --rate 10");
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(split(r.out, '\n').size(), 102u);  // header + 0 s, 0.1 s, ..., 10 s
  }
  EXPECT_EQ(examples, 4);  // one per group
}

}  // namespace
}  // namespace liespline
