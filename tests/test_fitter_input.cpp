// fit_trajectory on bad input: every case is a typed exception whose message names the list, the
// measurement index, its time and the valid range or value; dropped and merged measurements are
// counted in the report; options outside what is compiled or meaningful are named.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "liespline/io/spline_io.hpp"
#include "liespline/optimisation/fit_orders.hpp"
#include "liespline/optimisation/trajectory_fitter.hpp"
#include "test_support/exception_message.hpp"

namespace liespline {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

constexpr TimeNs kMs = 1'000'000;

using test::message_of;

/// Poses every 10 ms for 1 s along a slow screw motion; IMU samples every 5 ms.
FitInput clean_input(bool with_imu = false) {
  FitInput input;
  for (int n = 0; n <= 100; ++n) {
    const double t = 0.01 * n;
    input.poses.push_back({n * 10 * kMs, SO3d::exp(Eigen::Vector3d(0.1, 0.2, 0.3) * t), Eigen::Vector3d(t, 0.5 * t, 0.0)});
  }
  if (with_imu) {
    for (int n = 0; n <= 200; ++n) {
      input.imu.push_back({n * 5 * kMs, Eigen::Vector3d(0.1, 0.2, 0.3), Eigen::Vector3d(0.0, 0.0, 9.81)});
    }
  }
  return input;
}

ImuFitOptions imu_options() {
  ImuFitOptions imu;
  imu.noise = {1.6968e-4, 1.9393e-5, 2.0e-3, 3.0e-3, 200.0, std::nullopt};
  return imu;
}

TEST(FitterInput, CleanInputFits) {
  FitOptions options;
  options.imu = imu_options();
  const FitResult fit = fit_trajectory(clean_input(true), options);
  EXPECT_TRUE(fit.report.converged) << format_report(fit.report);
  EXPECT_EQ(fit.report.dropped_poses + fit.report.dropped_imu, 0u);
}

TEST(FitterInput, EmptyListsAreRejected) {
  EXPECT_THAT(message_of<InvalidArgument>([] { fit_trajectory({}, {}); }), HasSubstr("pose list is empty"));
  FitOptions options;
  options.imu = imu_options();
  EXPECT_THAT(message_of<InvalidArgument>([&] { fit_trajectory(clean_input(false), options); }),
              HasSubstr("IMU list is empty"));
  // IMU samples without IMU options would be ignored: that is refused rather than done silently.
  EXPECT_THAT(message_of<InvalidArgument>([] { fit_trajectory(clean_input(true), {}); }),
              HasSubstr("no IMU options (imu) are set"));
}

TEST(FitterInput, UnsortedMeasurementsNameBothIndicesAndTimes) {
  FitInput input = clean_input();
  std::swap(input.poses[40], input.poses[41]);
  EXPECT_THAT(message_of<InvalidArgument>([&] { fit_trajectory(input, {}); }),
              AllOf(HasSubstr("poses[41] at 400000000 ns"), HasSubstr("poses[40] at 410000000 ns"),
                    HasSubstr("sorted")));
  FitInput imu = clean_input(true);
  imu.imu[7].t_ns = imu.imu[6].t_ns - 1;
  FitOptions options;
  options.imu = imu_options();
  EXPECT_THAT(message_of<InvalidArgument>([&] { fit_trajectory(imu, options); }), HasSubstr("imu[7] at 29999999 ns"));
}

TEST(FitterInput, DuplicateTimestampIsAnErrorOrKeptFirstAndCounted) {
  FitInput input = clean_input();
  PoseSample repeated = input.poses[50];
  repeated.position.x() += 0.01;
  input.poses.insert(input.poses.begin() + 51, repeated);
  EXPECT_THAT(message_of<InvalidArgument>([&] { fit_trajectory(input, {}); }),
              AllOf(HasSubstr("poses[51] at 500000000 ns repeats the time stamp of poses[50]"),
                    HasSubstr("the duplicates policy keep-first")));
  FitOptions keep;
  keep.duplicates = io::DuplicatePolicy::kKeepFirst;
  const FitResult fit = fit_trajectory(input, keep);
  EXPECT_EQ(fit.report.duplicate_poses, 1u);
  EXPECT_EQ(fit.report.residual_rms.front().count, 101u);
}

TEST(FitterInput, NonFiniteValuesAreNamed) {
  FitInput input = clean_input();
  input.poses[3].position.y() = std::nan("");
  EXPECT_THAT(message_of<InvalidArgument>([&] { fit_trajectory(input, {}); }),
              AllOf(HasSubstr("poses[3] at 30000000 ns"), HasSubstr("position"), HasSubstr("nan")));
  input = clean_input(true);
  input.imu[12].accel.z() = std::numeric_limits<double>::infinity();
  FitOptions options;
  options.imu = imu_options();
  EXPECT_THAT(message_of<InvalidArgument>([&] { fit_trajectory(input, options); }),
              AllOf(HasSubstr("imu[12] at 60000000 ns"), HasSubstr("accel"), HasSubstr("inf")));
  input = clean_input(true);
  input.imu[0].gyro.x() = std::nan("");
  EXPECT_THAT(message_of<InvalidArgument>([&] { fit_trajectory(input, options); }),
              AllOf(HasSubstr("imu[0] at 0 ns"), HasSubstr("gyro")));
}

// Non-unit quaternions cannot reach the fitter: PoseSample holds an SO3d, which checks its norm
// on construction (the readers reject or normalise them within io::ReadOptions' tolerance); the
// fitter still re-checks. The inputs that can be wrong are times, positions and IMU vectors.

TEST(FitterInput, MeasurementsOutsideTheIntervalThrowOrAreDroppedAndCounted) {
  const FitInput input = clean_input(true);
  FitOptions options;
  options.imu = imu_options();
  options.interval_begin_ns = 100 * kMs;
  options.interval_end_ns = 900 * kMs;
  const std::string message = message_of<OutOfRange>([&] { fit_trajectory(input, options); });
  EXPECT_THAT(message, AllOf(HasSubstr("poses[0]"), HasSubstr("time 0 ns"), HasSubstr("[100000000, 900000000]")));
  try {
    fit_trajectory(input, options);
  } catch (const MeasurementOutOfRange& e) {
    EXPECT_EQ(e.list(), "poses");
    EXPECT_EQ(e.index(), 0u);
    EXPECT_EQ(e.time_ns(), 0);
  }
  options.out_of_range = OutOfRangePolicy::kDrop;
  const FitResult fit = fit_trajectory(input, options);
  EXPECT_EQ(fit.report.dropped_poses, 20u);  // 0…90 ms and 910…1000 ms
  EXPECT_EQ(fit.report.dropped_imu, 40u);    // 0…95 ms and 905…1000 ms
  EXPECT_EQ(fit.report.t_min_ns, 100 * kMs);
  EXPECT_GE(fit.report.t_max_ns, 900 * kMs);
  EXPECT_THAT(format_report(fit.report), HasSubstr("20 poses, 40 imu outside the interval"));
  options.interval_begin_ns = 2000 * kMs;
  options.interval_end_ns = 3000 * kMs;
  EXPECT_THAT(message_of<InvalidArgument>([&] { fit_trajectory(input, options); }), HasSubstr("no measurements inside"));
}

// A gap: poses at 100 Hz over [0, 1] s and [1.5, 2.5] s. Without the default bridging the error
// for the empty knots names it and the prior; with the prior, or by default, the fit bridges it
// and reports it (text and JSON).
TEST(FitterInput, GapsAreNamedAndReported) {
  FitInput input;
  for (TimeNs t = 0; t <= 2500 * kMs; t += 10 * kMs) {
    if (t > 1000 * kMs && t < 1500 * kMs) continue;
    input.poses.push_back({t, SO3d::exp(Eigen::Vector3d(0.0, 0.0, 1e-9 * static_cast<double>(t))),
                           Eigen::Vector3d(1e-9 * static_cast<double>(t), 0.0, 0.0)});
  }
  FitOptions options;
  options.knot_spacing_ns = 100 * kMs;
  options.bridge_gaps = false;
  EXPECT_THAT(message_of<InvalidArgument>([&] { fit_trajectory(input, options); }),
              AllOf(HasSubstr("has no measurement"),
                    HasSubstr("1 gap(s); the longest: poses from 1000000000 to 1500000000 ns (0.5 s)"),
                    HasSubstr("A smoothness prior (--smoothness acceleration) bridges gaps")));
  options.bridge_gaps = true;
  const FitReport bridged = fit_trajectory(input, options).report;
  ASSERT_TRUE(bridged.converged);
  ASSERT_TRUE(bridged.bridging_prior);
  EXPECT_THAT(format_report(bridged), HasSubstr("gaps bridged: acceleration prior"));
  EXPECT_EQ(nlohmann::json::parse(report_to_json(bridged))["bridging_prior"]["derivative"], 2);
  options.smoothness = SmoothnessPrior{};
  const FitReport r = fit_trajectory(input, options).report;
  ASSERT_TRUE(r.converged);
  ASSERT_EQ(r.gaps.size(), 1u);
  EXPECT_EQ(r.gaps[0].list, "poses");
  EXPECT_EQ(r.gaps[0].begin_ns, 1000 * kMs);
  EXPECT_EQ(r.gaps[0].end_ns, 1500 * kMs);
  EXPECT_THAT(format_report(r), HasSubstr("gap in poses: 1000000000 to 1500000000 ns (0.5 s)"));
  const auto json = nlohmann::json::parse(report_to_json(r));
  EXPECT_EQ(json["gaps"].size(), 1u);
  EXPECT_EQ(json["gaps"][0]["end_ns"], 1500 * kMs);
  // Regular sampling has none.
  std::erase_if(input.poses, [](const PoseSample& p) { return p.t_ns > 1000 * kMs; });
  EXPECT_TRUE(fit_trajectory(input, options).report.gaps.empty());
}

// Five poses 0.5 s apart on 0.1 s knots: control point 1 (support (−0.2, 0.2) s) has no pose of
// its own once control point 0 took the one at 0 (Schoenberg–Whitney). Three poses are fewer than
// the 4 an order-4 spline needs at all.
TEST(FitterInput, TooFewMeasurementsForTheKnotsNameTheControlPoint) {
  FitInput input;
  for (int n = 0; n < 5; ++n) input.poses.push_back({n * 500 * kMs, SO3d(), Eigen::Vector3d::Zero()});
  FitOptions options;
  options.knot_spacing_ns = 100 * kMs;
  options.bridge_gaps = false;
  const std::string message = message_of<InvalidArgument>([&] { fit_trajectory(input, options); });
  EXPECT_THAT(message, AllOf(HasSubstr("too few measurements"), HasSubstr("control point 1 of 23"),
                             HasSubstr("support within the interval: [0, 200000000] ns")));
  // A smoothness prior bridges the empty segments.
  options.smoothness = SmoothnessPrior{};
  EXPECT_TRUE(fit_trajectory(input, options).report.converged);
  input.poses.resize(3);
  options.smoothness.reset();
  EXPECT_THAT(message_of<InvalidArgument>([&] { fit_trajectory(input, options); }),
              AllOf(HasSubstr("4 distinct times or more"), HasSubstr("there are 3")));
}

TEST(FitterInput, UnsupportedOrdersAndModesNameTheRange) {
  // The ranges are the compiled ones (LIESPLINE_FIT_ORDERS, LIESPLINE_AUTODIFF_FIT_ORDERS).
  const auto range = [](int lo, int hi) { return "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]"; };
  const auto rejected = [&](FitOptions options, int order) {
    options.order = order;
    return message_of<InvalidArgument>([&] { fit_trajectory(clean_input(), options); });
  };
  FitOptions options;
  const std::string analytic = range(kMinFitOrder, kMaxFitOrder);
  EXPECT_THAT(rejected(options, kMaxFitOrder + 1),
              AllOf(HasSubstr("order = " + std::to_string(kMaxFitOrder + 1)), HasSubstr("analytic"), HasSubstr(analytic)));
  EXPECT_THAT(rejected(options, kMinFitOrder - 1), HasSubstr(analytic));
  options.jacobians = JacobianMode::kAutodiff;
  const std::string autodiff = range(kMinAutodiffFitOrder, kMaxAutodiffFitOrder);
  for (const int order : {kMinAutodiffFitOrder - 1, kMaxAutodiffFitOrder + 1}) {
    EXPECT_THAT(rejected(options, order),
                AllOf(HasSubstr("order = " + std::to_string(order)), HasSubstr("autodiff"), HasSubstr(autodiff)));
  }
}

TEST(FitterInput, InvalidOptionsAreNamed) {
  const FitInput input = clean_input(true);
  const auto expect = [&](const FitOptions& options, const std::string& what) {
    EXPECT_THAT(message_of<InvalidArgument>([&] { fit_trajectory(input, options); }), HasSubstr(what));
  };
  FitOptions base;
  base.imu = imu_options();
  {
    FitOptions o = base;
    o.knot_spacing_ns = 0;
    expect(o, "knot_spacing_ns = 0 ns is invalid");
  }
  {
    FitOptions o = base;
    o.pose_noise.position_sigma_m = -1.0;
    expect(o, "pose_noise.position_sigma_m = -1");
  }
  {
    FitOptions o = base;
    o.imu->noise.rate_hz = 0.0;
    expect(o, "imu.noise.rate_hz = 0");
  }
  {
    FitOptions o = base;
    o.model = TrajectoryModel::kSO3;
    expect(o, "the so3 model (model) has no position, so the accelerometer cannot be used (imu.use_accelerometer)");
  }
  {
    FitOptions o = base;
    o.smoothness = SmoothnessPrior{.derivative = 1};
    expect(o, "smoothness.derivative = 1");
  }
  {
    FitOptions o = base;
    o.order = 3;
    o.smoothness = SmoothnessPrior{.derivative = 3};
    if (is_fit_order(3)) expect(o, "smoothness.derivative = 3 needs order > 3");  // else the order's range is named first
  }
  {
    FitOptions o = base;
    o.threads = 0;
    expect(o, "threads = 0");
  }
  {
    FitOptions o = base;
    o.imu->estimate_time_offset = true;
    o.imu->initial_time_offset_s = 0.2;
    expect(o, "imu.initial_time_offset_s = 0.2");
  }
  {
    FitOptions o = base;
    o.imu->gravity = Eigen::Vector3d::Zero();
    expect(o, "imu.gravity");
  }
}

// Each front end names the options its own way: InvalidFitOption keeps the FitOptions paths apart
// from the text, and message() re-spells every one of them.
TEST(FitterInput, InvalidOptionsCarryTheirPathsForEachFrontEnd) {
  const FitInput input = clean_input(true);
  FitOptions o;
  o.imu = imu_options();
  o.imu->estimate_time_offset = true;
  o.imu->initial_time_offset_s = 0.2;
  try {
    fit_trajectory(input, o);
    FAIL() << "no InvalidFitOption";
  } catch (const InvalidFitOption& e) {
    EXPECT_THAT(e.option_paths(), testing::ElementsAre("imu.initial_time_offset_s", "imu.max_time_offset_s"));
    const std::string renamed = e.message([](const std::string& path) { return "<" + path + ">"; });
    EXPECT_THAT(renamed, AllOf(HasSubstr("<imu.initial_time_offset_s> = 0.2 s is invalid"),
                               HasSubstr("s (<imu.max_time_offset_s>)")));
    EXPECT_EQ(std::string(e.what()), e.message([](const std::string& path) { return path; }));
  }
}

TEST(FitterInput, WithoutPosesOnlyTheGyroscopeOrientationIsAccepted) {
  FitInput input = clean_input(true);
  input.poses.clear();
  FitOptions options;
  options.imu = imu_options();
  EXPECT_THAT(message_of<InvalidArgument>([&] { fit_trajectory(input, options); }), HasSubstr("without poses"));
  options.model = TrajectoryModel::kSO3;
  options.imu->use_accelerometer = false;
  EXPECT_THAT(message_of<InvalidArgument>([&] { fit_trajectory(input, options); }),
              HasSubstr("gyroscope bias is not observable"));
  options.imu->estimate_gyroscope_bias = false;
  const FitResult fit = fit_trajectory(input, options);
  EXPECT_EQ(fit.spline.group, io::GroupKind::kSO3);
  ASSERT_EQ(fit.report.residual_rms.size(), 1u);
  EXPECT_EQ(fit.report.residual_rms[0].sensor, "gyroscope");
  EXPECT_LT(fit.report.residual_rms[0].rms.maxCoeff(), 1e-3);  // a constant rate is representable
}

TEST(FitterInput, ProgressCallbackSeesEveryIterationAndItsExceptionPropagates) {
  FitOptions options;
  std::vector<FitProgress> seen;
  options.progress = [&](const FitProgress& p) { seen.push_back(p); };
  const FitResult fit = fit_trajectory(clean_input(), options);
  ASSERT_FALSE(seen.empty());
  // Every solve (the knot-spacing trials and the noise rounds too) reports its iteration 0 as well.
  EXPECT_EQ(static_cast<int>(seen.size()), fit.report.iterations + fit.report.solves);
  EXPECT_GT(fit.report.solves, 1);
  EXPECT_EQ(seen.front().iteration, 0);
  EXPECT_DOUBLE_EQ(seen.back().cost, fit.report.final_cost);
  options.progress = [](const FitProgress&) { throw std::runtime_error("stop here"); };
  EXPECT_THAT(message_of<std::runtime_error>([&] { fit_trajectory(clean_input(), options); }), HasSubstr("stop here"));
}

TEST(FitterInput, ReportFormatsNameEveryQuantity) {
  FitOptions options;
  options.imu = imu_options();
  const FitResult fit = fit_trajectory(clean_input(true), options);
  const std::string text = format_report(fit.report);
  EXPECT_THAT(text, AllOf(HasSubstr("rms position [m]"), HasSubstr("rms gyroscope [rad/s]"),
                          HasSubstr("gyroscope bias"), HasSubstr("gravity")));
  EXPECT_THAT(text, HasSubstr("solve time [s]: residual evaluation "));
  const auto json = nlohmann::json::parse(report_to_json(fit.report));
  EXPECT_EQ(json["final_cost"].get<double>(), fit.report.final_cost);
  EXPECT_EQ(json["iterations"].get<int>(), fit.report.iterations);
  const SolveTimes& times = fit.report.solve_times;
  EXPECT_EQ(json["solve_times"], nlohmann::json({{"residual_evaluation_s", times.residual_evaluation_s},
                                                 {"jacobian_evaluation_s", times.jacobian_evaluation_s},
                                                 {"linear_solver_s", times.linear_solver_s},
                                                 {"other_s", times.other_s}}));
  ASSERT_EQ(json["residual_rms"].size(), fit.report.residual_rms.size());
  EXPECT_EQ(json["residual_rms"][0]["sensor"], fit.report.residual_rms[0].sensor);
  EXPECT_EQ(json["residual_rms"][0]["rms"][2].get<double>(), fit.report.residual_rms[0].rms.z());
  ASSERT_TRUE(fit.report.accelerometer_bias && fit.report.imu_to_body);
  EXPECT_EQ(json["accelerometer_bias"][1].get<double>(), fit.report.accelerometer_bias->y());
  EXPECT_EQ(json["imu_to_body"][3].get<double>(), fit.report.imu_to_body->parameters()[3]);  // qw last
  EXPECT_TRUE(json["imu_time_offset_s"].is_number());
  // Unset values are null, not absent: a reader finds every key.
  const auto pose_only = nlohmann::json::parse(report_to_json(fit_trajectory(clean_input(), FitOptions{}).report));
  EXPECT_TRUE(pose_only.contains("gravity") && pose_only["gravity"].is_null());
  EXPECT_TRUE(pose_only["imu_to_body"].is_null());
}

// A robust loss bounds the pull of an outlier: one pose 0.5 m off moves the spline there by a
// fraction of that without a loss, and by less than a fifth of it with Huber at 3σ.
TEST(FitterInput, HuberLossLimitsTheInfluenceOfAnOutlier) {
  FitInput input = clean_input();
  const Eigen::Vector3d clean = input.poses[50].position;
  input.poses[50].position.z() += 0.5;
  const auto pull = [&](RobustLoss loss) {
    FitOptions options;
    options.loss = loss;
    options.loss_scale = 3.0;
    options.max_iterations = 100;
    const FitResult fit = fit_trajectory(input, options);
    const auto spline = io::spline_from_description<SplitSpline<4>>(fit.spline);
    return (spline.position_spline().value(input.poses[50].t_ns).vector() - clean).norm();
  };
  const double plain = pull(RobustLoss::kNone), huber = pull(RobustLoss::kHuber), cauchy = pull(RobustLoss::kCauchy);
  EXPECT_GT(plain, 0.05);
  EXPECT_LT(huber, 0.2 * plain);
  EXPECT_LT(cauchy, 0.2 * plain);
}

// Threads change the schedule, not the result.
TEST(FitterInput, ThreadsGiveTheSameFit) {
  FitOptions options;
  options.imu = imu_options();
  const FitReport one = fit_trajectory(clean_input(true), options).report;
  options.threads = 2;
  const FitReport two = fit_trajectory(clean_input(true), options).report;
  EXPECT_NEAR(two.final_cost, one.final_cost, 1e-9 * one.final_cost);
  EXPECT_EQ(two.iterations, one.iterations);
}

}  // namespace
}  // namespace liespline
