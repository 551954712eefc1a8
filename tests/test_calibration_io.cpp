// Kalibr target yaml (aprilgrid, checkerboard) and the corner-observation CSV: correct reads,
// exact round trips, and every rejected input raising TextFormatError at file:line:column with
// the key or column, the offending text and the valid values.

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <tuple>
#include <utility>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include <gtest/gtest.h>

#include "liespline/io/corner_observations.hpp"
#include "liespline/io/kalibr_target.hpp"
#include "test_support/exception_message.hpp"
#include "test_support/text_error_checks.hpp"

namespace liespline::io {
namespace {

using calibration::AprilGrid;
using calibration::CalibrationTarget;
using calibration::Checkerboard;
using calibration::TargetType;
using test::column_of;
using test::expect_text_error;
using test::message_of;

CalibrationTarget target_from(const std::string& text) {
  std::istringstream in(text);
  return read_kalibr_target(in, "target.yaml");
}

// TUM-VI's aprilgrid.yaml, comments as Kalibr's template has them.
const std::string kTumViAprilGrid =
    "target_type: 'aprilgrid' #gridtype\n"
    "tagCols: 6               #number of apriltags\n"
    "tagRows: 6               #number of apriltags\n"
    "tagSize: 0.088           #size of apriltag, edge to edge [m]\n"
    "tagSpacing: 0.3          #ratio of space between tags to tagSize\n";

const std::string kCheckerboard =
    "target_type: 'checkerboard'\n"
    "targetCols: 6\n"
    "targetRows: 7\n"
    "rowSpacingMeters: 0.06\n"
    "colSpacingMeters: 0.05\n";

// The geometry of a target as one comparable tuple (exact comparison of the doubles).
auto geometry_of(const CalibrationTarget& target) {
  if (const auto* grid = std::get_if<AprilGrid>(&target.geometry())) {
    return std::make_tuple(TargetType::kAprilGrid, grid->tag_cols, grid->tag_rows, grid->tag_size_m, grid->tag_spacing);
  }
  const auto& board = std::get<Checkerboard>(target.geometry());
  return std::make_tuple(TargetType::kCheckerboard, board.target_cols, board.target_rows, board.row_spacing_m,
                         board.col_spacing_m);
}

TEST(KalibrTarget, ReadsTumViAprilGridAndACheckerboard) {
  const CalibrationTarget april = target_from(kTumViAprilGrid);
  EXPECT_EQ(geometry_of(april), geometry_of(CalibrationTarget(AprilGrid{6, 6, 0.088, 0.3})));
  EXPECT_EQ(april.corner_count(), 144);
  const CalibrationTarget board = target_from(kCheckerboard);
  EXPECT_EQ(geometry_of(board), geometry_of(CalibrationTarget(Checkerboard{6, 7, 0.06, 0.05})));
  EXPECT_EQ(board.corner_count(), 42);
}

TEST(KalibrTarget, WriterRoundTripsExactly) {
  for (const CalibrationTarget& target : {CalibrationTarget(AprilGrid{5, 4, 0.1 / 3.0, 0.3}),
                                          CalibrationTarget(Checkerboard{8, 11, 0.0254 * 1.5, 1.0 / 7.0})}) {
    std::ostringstream out;
    write_kalibr_target(out, target);
    EXPECT_EQ(geometry_of(target_from(out.str())), geometry_of(target)) << out.str();
  }
}

// kTumViAprilGrid with line `line` (1-based) replaced.
std::string april_with(std::size_t line, const std::string& replacement) {
  std::istringstream in(kTumViAprilGrid);
  std::string text, row;
  for (std::size_t i = 1; std::getline(in, row); ++i) text += (i == line ? replacement : row) + "\n";
  return text;
}

TEST(KalibrTarget, BadInputNamesTheFileTheKeyAndTheValidValues) {
  const auto read = [](const std::string& text) { return [text] { target_from(text); }; };
  expect_text_error(read(april_with(4, "")), 6, 1,
                    {"missing key 'tagSize'", "target_type, tagCols, tagRows, tagSize, tagSpacing"});
  expect_text_error(read(april_with(1, "")), 6, 1, {"missing key 'target_type'", "aprilgrid, checkerboard"});
  const std::string apriltag = "target_type: 'apriltag'";
  expect_text_error(read(april_with(1, apriltag)), 1, column_of(apriltag, "'apriltag'"),
                    {"target_type = 'apriltag' is invalid; valid: aprilgrid, checkerboard"});
  for (const std::string value : {"six", "6.5", "6x", "''"}) {
    const std::string row = "tagCols: " + value;
    expect_text_error(read(april_with(2, row)), 2, column_of(row, value), {"tagCols", "is not an integer", "[1, 10000]"});
  }
  expect_text_error(read(april_with(3, "tagRows: 0")), 3, 10, {"tagRows = 0 is out of range; valid: [1, 10000]"});
  expect_text_error(read(april_with(3, "tagRows: 99999999999999999999")), 3, 10, {"tagRows", "out of range"});
  expect_text_error(read(april_with(4, "tagSize: -0.088")), 4, 10,
                    {"tagSize = -0.088 is out of range; valid: a finite number > 0"});
  expect_text_error(read(april_with(4, "tagSize: abc")), 4, 10, {"tagSize", "'abc' is malformed"});
  expect_text_error(read(april_with(4, "tagSize: [1, 2]")), 4, 10, {"tagSize must be a single value"});
  expect_text_error(read(april_with(5, "tagSpacing: nan")), 5, 13, {"tagSpacing", "not finite"});
  expect_text_error(read(april_with(5, "tagSpacing: -0.1")), 5, 13, {"tagSpacing = -0.1", "valid: a finite number >= 0"});
  expect_text_error(read(kTumViAprilGrid + "tagSize: 0.1\n"), 6, 1,
                    {"duplicate key 'tagSize' (already set on line 4)"});
  expect_text_error(read(kTumViAprilGrid + "tagSize: 0.1\n"), 6, 1, {"target.yaml:6:1: "});
  expect_text_error(read(kCheckerboard + "tagSize: 0.1\n"), 6, 1,
                    {"key 'tagSize' belongs to a target_type 'aprilgrid' file", "targetCols, targetRows"});
  std::string one_column = kCheckerboard;
  one_column.replace(one_column.find("targetCols: 6"), 13, "targetCols: 1");
  expect_text_error(read(one_column), 2, 13, {"targetCols = 1 is out of range; valid: [2, 10000]"});
  expect_text_error(read("# nothing here\n"), 2, 1, {"no keys", "target_type"});
  expect_text_error(read("target_type: [aprilgrid]\n"), 1, 14, {"target_type must be a single value"});
  EXPECT_THROW(read_kalibr_target(std::filesystem::path("/nonexistent/aprilgrid.yaml")), FileError);
}

// ---- corner observations ----

std::vector<CornerFrame> corners_from(const std::string& text, const CornerObservationLimits& limits = {}) {
  std::istringstream in(text);
  return read_corner_observations(in, "corners.csv", limits);
}

const std::string kHeader = "timestamp_ns,camera,corner_id,u,v\n";

TEST(CornerObservations, RoundTripIsBitExact) {
  std::mt19937_64 random(5);
  std::uniform_real_distribution<double> pixel(-0.5, 751.5);
  std::vector<CornerFrame> frames;
  for (int image = 0; image < 4; ++image) {
    for (int camera = 0; camera < 2; ++camera) {
      CornerFrame frame{1'403'715'273'262'142'976 + image * 50'000'000LL, camera, {}};
      for (int id = 0; id < 144; id += 7 + camera) frame.corners.push_back({id, {pixel(random), pixel(random)}});
      frames.push_back(frame);
    }
  }
  frames[3].corners.push_back({143, {-0.5, 1e-300}});  // extremes survive too
  std::ostringstream out;
  write_corner_observations(out, frames);
  const std::vector<CornerFrame> back = corners_from(out.str());
  ASSERT_EQ(back.size(), frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    EXPECT_EQ(back[i].t_ns, frames[i].t_ns);
    EXPECT_EQ(back[i].camera, frames[i].camera);
    ASSERT_EQ(back[i].corners.size(), frames[i].corners.size());
    for (std::size_t c = 0; c < frames[i].corners.size(); ++c) {
      EXPECT_EQ(back[i].corners[c].corner_id, frames[i].corners[c].corner_id);
      EXPECT_EQ(back[i].corners[c].pixel.x(), frames[i].corners[c].pixel.x());  // bit for bit
      EXPECT_EQ(back[i].corners[c].pixel.y(), frames[i].corners[c].pixel.y());
    }
  }
  EXPECT_EQ(corner_observation_rows(back).size(), corner_observation_rows(frames).size());

  // Comments go right after the header as "# ..." lines, and the reader skips them.
  const std::vector<std::string> comments = {"made by a test", "cam0: 4 images"};
  std::ostringstream commented;
  write_corner_observations(commented, frames, comments);
  EXPECT_EQ(commented.str().rfind("timestamp_ns,camera,corner_id,u,v\n# made by a test\n# cam0: 4 images\n", 0), 0u);
  EXPECT_EQ(corner_observation_rows(corners_from(commented.str())).size(), corner_observation_rows(frames).size());
  std::ostringstream broken;
  const std::vector<std::string> two_lines = {"one\ntwo"};
  EXPECT_THROW(write_corner_observations(broken, frames, two_lines), InvalidArgument);
}

TEST(CornerObservations, GroupsRowsIntoFramesSortedByTimeAndCamera) {
  // Camera 1's image comes first in the file; camera 0's two rows at 100 ns sit around a comment.
  const auto frames = corners_from(kHeader +
                                   "200,1,5,10.5,20.25\n"
                                   "100,0,3,1,2\n"
                                   "# a comment\n"
                                   "100,0,4,3,4\n"
                                   "200,0,3,5,6\n"
                                   "250,1,7,7,8\n");
  ASSERT_EQ(frames.size(), 4u);
  EXPECT_EQ(std::make_pair(frames[0].t_ns, frames[0].camera), std::make_pair(TimeNs(100), 0));
  EXPECT_EQ(std::make_pair(frames[1].t_ns, frames[1].camera), std::make_pair(TimeNs(200), 0));
  EXPECT_EQ(std::make_pair(frames[2].t_ns, frames[2].camera), std::make_pair(TimeNs(200), 1));
  EXPECT_EQ(std::make_pair(frames[3].t_ns, frames[3].camera), std::make_pair(TimeNs(250), 1));
  ASSERT_EQ(frames[0].corners.size(), 2u);
  EXPECT_EQ(frames[0].corners[1].corner_id, 4);
  EXPECT_EQ(frames[0].corners[1].pixel, Eigen::Vector2d(3, 4));
  EXPECT_EQ(frames[2].corners[0].pixel, Eigen::Vector2d(10.5, 20.25));
}

TEST(CornerObservations, BadRowsAreNamedByLineAndColumn) {
  const auto read = [](const std::string& text) { return [text] { corners_from(text); }; };
  const auto second_row = [&](const std::string& row) { return read(kHeader + "100,0,1,1,2\n" + row + "\n"); };
  expect_text_error(read(""), 1, 1, {"empty file", "timestamp_ns,camera,corner_id,u,v"});
  expect_text_error(read(kHeader), 2, 1, {"no data rows"});
  expect_text_error(read(kHeader + "# only a comment\n"), 3, 1, {"no data rows"});
  expect_text_error(read("timestamp,camera,corner_id,u,v\n100,0,1,1,2\n"), 1, 10,
                    {"not a corner-observation header", "expected exactly 'timestamp_ns,camera,corner_id,u,v'"});
  expect_text_error(read("#timestamp_ns,camera,corner_id,u,v\n"), 1, 1, {"not a corner-observation header"});
  expect_text_error(second_row("1.5,0,3,1,2"), 3, 1, {"time '1.5'", "integer number of nanoseconds"});
  expect_text_error(second_row("99999999999999999999,0,3,1,2"), 3, 1, {"does not fit in int64"});
  expect_text_error(second_row("200,-1,3,1,2"), 3, 5, {"camera -1 is out of range; valid: [0, 2147483647]"});
  expect_text_error(second_row("200,a,3,1,2"), 3, 5, {"camera 'a' is not an integer"});
  expect_text_error(second_row("200,0,x,1,2"), 3, 7, {"corner_id 'x' is not an integer"});
  expect_text_error(second_row("200,0,3.0,1,2"), 3, 7, {"corner_id '3.0' is not an integer"});
  const std::string nan_u = "200,0,3,nan,2";
  expect_text_error(second_row(nan_u), 3, column_of(nan_u, "nan"), {"u: 'nan' is not finite"});
  const std::string inf_v = "200,0,3,1,-inf";
  expect_text_error(second_row(inf_v), 3, column_of(inf_v, "-inf"), {"v: '-inf' is not finite"});
  expect_text_error(second_row("200,0,3,1,2e"), 3, 11, {"v: number '2e' is malformed"});
  const std::string short_row = "200,0,3,1";
  expect_text_error(second_row(short_row), 3, short_row.size() + 1, {"has 4 columns; expected 5"});
  expect_text_error(second_row("200,0,3,1,2,9"), 3, 13, {"has 6 columns; expected 5"});
  expect_text_error(second_row("100,0,1,4,5"), 3, 7,
                    {"corner_id 1 appears twice in the frame of camera 0 at 100 ns (also on line 2)"});
  expect_text_error(second_row("99,0,2,1,2"), 3, 1,
                    {"time 99 ns of camera 0 is before 100 ns on line 2", "non-decreasing time order"});
  // Another camera may be behind camera 0, and camera 0 may come back to a later frame.
  EXPECT_EQ(corners_from(kHeader + "100,0,1,1,2\n99,1,1,1,2\n100,0,2,1,2\n").size(), 2u);
}

TEST(CornerObservations, LimitsOfTargetCamerasAndImages) {
  const auto read = [](const std::string& rows, const CornerObservationLimits& limits) {
    return [rows, limits] { corners_from(kHeader + rows, limits); };
  };
  CornerObservationLimits target;
  target.corner_count = 144;  // TUM-VI's 6 x 6 AprilGrid
  EXPECT_EQ(corners_from(kHeader + "100,0,143,1,2\n", target).size(), 1u);
  expect_text_error(read("100,0,143,1,2\n100,0,144,1,2\n", target), 3, 7,
                    {"corner_id 144 is out of range; valid: [0, 143] (the target's 144 corners)"});
  CornerObservationLimits cameras;
  cameras.camera_count = 2;
  expect_text_error(read("100,2,0,1,2\n", cameras), 2, 5, {"camera 2 is out of range; valid: [0, 1] (the camchain's 2 cameras)"});
  CornerObservationLimits images;
  images.image_sizes = {{752, 480}, {640, 512}};
  EXPECT_EQ(corners_from(kHeader + "100,0,0,-0.5,-0.5\n100,0,1,751.5,479.5\n100,1,0,639.5,511.5\n", images).size(), 2u);
  expect_text_error(read("100,0,0,751.6,2\n", images), 2, 9,
                    {"u = 751.6 is outside camera 0's image (752 x 480 pixels); valid: [-0.5, 751.5]"});
  expect_text_error(read("100,1,0,1,-0.51\n", images), 2, 11, {"v = -0.51 is outside camera 1's image", "[-0.5, 511.5]"});
  expect_text_error(read("100,2,0,1,2\n", images), 2, 5, {"camera 2 is out of range; valid: [0, 1]"});
  CornerObservationLimits inconsistent;
  inconsistent.camera_count = 3;
  inconsistent.image_sizes = {{752, 480}};
  EXPECT_NE(message_of<InvalidArgument>(read("100,0,0,1,2\n", inconsistent)).find("1 image sizes for camera_count = 3"),
            std::string::npos);
  CornerObservationLimits no_pixels;
  no_pixels.image_sizes = {{0, 480}};
  EXPECT_NE(message_of<InvalidArgument>(read("100,0,0,1,2\n", no_pixels)).find("0 x 480 is invalid"), std::string::npos);
}

TEST(CornerObservations, WriterRefusesWhatTheReaderWouldNotGiveBack) {
  const auto write = [](std::vector<CornerFrame> frames) {
    return [frames] {
      std::ostringstream out;
      write_corner_observations(out, frames);
    };
  };
  const CornerFrame good{100, 0, {{1, {1.0, 2.0}}}};
  const auto has = [](const std::string& message, const std::string& part) {
    EXPECT_NE(message.find(part), std::string::npos) << message;
  };
  has(message_of<InvalidArgument>(write({good, good})), "strictly sorted by (time, camera)");
  has(message_of<InvalidArgument>(write({CornerFrame{100, 0, {}}})), "has no corners");
  has(message_of<InvalidArgument>(write({CornerFrame{100, 0, {{1, {1, 2}}, {1, {3, 4}}}}})), "repeated");
  has(message_of<InvalidArgument>(write({CornerFrame{100, -1, {{1, {1, 2}}}}})), "camera index must be >= 0");
  has(message_of<InvalidArgument>(write({CornerFrame{100, 0, {{1, {1, std::nan("")}}}}})), "non-finite pixel");
  EXPECT_NO_THROW(write({good, CornerFrame{100, 1, {{1, {1, 2}}}}})());
}

// The path versions: written through a temporary and renamed, read back; a directory or a
// missing file is a FileError.
TEST(CalibrationFiles, WriteAndReadThroughPaths) {
  const std::filesystem::path directory =
      std::filesystem::temp_directory_path() / ("liespline_calibration_io_" + std::to_string(::getpid()));
  std::filesystem::create_directories(directory);
  const CalibrationTarget target(AprilGrid{6, 6, 0.088, 0.3});
  write_kalibr_target(directory / "aprilgrid.yaml", target);
  EXPECT_EQ(geometry_of(read_kalibr_target(directory / "aprilgrid.yaml")), geometry_of(target));
  const std::vector<CornerFrame> frames = {{100, 0, {{3, {1.25, 2.5}}}}, {100, 1, {{4, {3.0, 4.0}}}}};
  write_corner_observations(directory / "corners.csv", frames);
  const std::vector<CornerFrame> back = read_corner_observations(directory / "corners.csv");
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[1].corners[0].pixel, Eigen::Vector2d(3.0, 4.0));
  EXPECT_THROW(read_corner_observations(directory), FileError);
  EXPECT_THROW(read_corner_observations(directory / "missing.csv"), FileError);
  EXPECT_THROW(read_kalibr_target(directory), FileError);
  std::filesystem::remove_all(directory);
}

}  // namespace
}  // namespace liespline::io
