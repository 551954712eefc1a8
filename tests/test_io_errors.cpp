// Every rejected spline file raises io::FormatError (or io::FileError) whose message names the
// source, the offending value and the valid range.

#include <array>
#include <cmath>
#include <filesystem>
#include <functional>
#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "liespline/io/spline_io.hpp"
#include "liespline/io/visit_spline.hpp"

namespace liespline {
namespace {

// Runs f, expects an exception of type E whose message contains every fragment.
template <class E>
void expect_error(const std::function<void()>& f, std::initializer_list<std::string> fragments) {
  try {
    f();
    ADD_FAILURE() << "no exception; expected one mentioning \"" << *fragments.begin() << "\"";
  } catch (const E& e) {
    const std::string message = e.what();
    for (const std::string& fragment : fragments) {
      EXPECT_NE(message.find(fragment), std::string::npos) << "message: " << message << "\nlacks: " << fragment;
    }
  }
}

// A spline file as editable fields; values are JSON text.
struct SplineText {
  std::vector<std::pair<std::string, std::string>> fields;
  std::vector<std::string> points;

  static SplineText se3(int order = 4, int count = 5) {
    SplineText s;
    s.fields = {{"format", "\"liespline-spline/1\""}, {"group", "\"SE3\""}, {"order", std::to_string(order)},
                {"t0_ns", "1000"}, {"dt_ns", "250"}};
    const std::array<std::string, 2> points{"[0, 0, 0, 1, -1, 0.5, 2]", "[0, 0.6, 0, 0.8, 1, 2, 3]"};
    for (int m = 0; m < count; ++m) s.points.push_back(points[static_cast<std::size_t>(m % 2)]);
    return s;
  }
  static SplineText rn(int dim, int order = 4) {
    SplineText s;
    s.fields = {{"format", "\"liespline-spline/1\""}, {"group", "\"Rn\""}, {"dim", std::to_string(dim)},
                {"order", std::to_string(order)}, {"t0_ns", "0"}, {"dt_ns", "10"}};
    for (int m = 0; m < order; ++m) {
      std::string point = "[";
      for (int c = 0; c < dim; ++c) point += (c ? ", " : "") + std::to_string(m + c);
      s.points.push_back(point + "]");
    }
    return s;
  }
  SplineText with(const std::string& key, const std::string& value) const {
    SplineText s = *this;
    for (auto& [k, v] : s.fields) {
      if (k == key) {
        v = value;
        return s;
      }
    }
    s.fields.emplace_back(key, value);
    return s;
  }
  SplineText without(const std::string& key) const {
    SplineText s = *this;
    std::erase_if(s.fields, [&](const auto& field) { return field.first == key; });
    return s;
  }
  SplineText with_point(std::size_t m, const std::string& point) const {
    SplineText s = *this;
    s.points.at(m) = point;
    return s;
  }
  std::string text(bool with_points = true) const {
    std::string out = "{\n";
    for (const auto& [k, v] : fields) out += "  \"" + k + "\": " + v + ",\n";
    if (!with_points) return out.substr(0, out.size() - 2) + "\n}\n";
    out += "  \"control_points\": [\n";
    for (std::size_t m = 0; m < points.size(); ++m) out += "    " + points[m] + (m + 1 < points.size() ? ",\n" : "\n");
    return out + "  ]\n}\n";
  }
};

void expect_parse_error(const std::string& text, std::initializer_list<std::string> fragments) {
  expect_error<io::FormatError>([&] { io::parse_spline_description(text, "bad.json"); }, fragments);
}

void expect_visit_error(const std::string& text, std::initializer_list<std::string> fragments) {
  expect_error<io::FormatError>(
      [&] { io::visit_spline(io::parse_spline_description(text, "bad.json"), [](const auto&) {}); }, fragments);
}

TEST(SplineIoErrors, BaseTextsAreValid) {
  EXPECT_NO_THROW((io::spline_from_json<UniformSpline<SE3d, 4>>(SplineText::se3().text())));
  EXPECT_NO_THROW((io::spline_from_json<UniformSpline<Rnd<2>, 4>>(SplineText::rn(2).text())));
}

TEST(SplineIoErrors, MalformedJsonNamesTheSourceAndLine) {
  // The comma after "order" (line 4) is missing.
  std::string text = SplineText::se3().text();
  text.erase(text.find("4,\n") + 1, 1);
  expect_parse_error(text, {"bad.json", "not valid JSON", "line 5"});
  expect_parse_error("[1, 2]", {"bad.json", "top level must be a JSON object", "[1,2]"});
}

TEST(SplineIoErrors, NanAndNonNumbersAreRejected) {
  const SplineText s = SplineText::se3();
  // NaN is not JSON: the parser names its line (control point 2 is on line 10).
  expect_parse_error(s.with_point(2, "[0, 0, 0, 1, NaN, 0, 0]").text(), {"bad.json", "not valid JSON", "line 10"});
  expect_parse_error(s.with_point(2, "[0, 0, 0, 1, 1e999, 0, 0]").text(), {"bad.json", "1e999"});
  expect_parse_error(s.with_point(2, "[0, 0, 0, 1, \"abc\", 0, 0]").text(),
                     {"control point 2, value 4 is \"abc\"", "expected a finite number"});
  expect_parse_error(s.with_point(1, "[0, 0, 0, 1, 0, null, 0]").text(), {"control point 1, value 5 is null"});
  expect_parse_error(s.with_point(3, "{\"x\": 1}").text(), {"control point 3 must be an array [qx,qy,qz,qw,tx,ty,tz]"});
}

TEST(SplineIoErrors, UnknownFormatGroupAndField) {
  const SplineText s = SplineText::se3();
  expect_parse_error(s.with("format", "\"liespline-spline/2\"").text(),
                     {"unknown format \"liespline-spline/2\"", "\"liespline-spline/1\""});
  expect_parse_error(s.with("group", "\"SO4\"").text(),
                     {"unknown group \"SO4\"", "\"SO3\", \"SE3\", \"R3xSO3\", \"Rn\""});
  expect_parse_error(s.with("degree", "3").text(), {"unknown field \"degree\"", "valid fields: format, group"});
}

TEST(SplineIoErrors, MissingFields) {
  const SplineText s = SplineText::se3();
  for (const std::string field : {"format", "group", "order", "t0_ns", "dt_ns"}) {
    expect_parse_error(s.without(field).text(), {"bad.json: missing field \"" + field + "\""});
  }
  expect_parse_error(s.text(false), {"missing field \"control_points\""});
  expect_parse_error(SplineText::rn(3).without("dim").text(), {"missing field \"dim\""});
}

TEST(SplineIoErrors, MistypedFields) {
  const SplineText s = SplineText::se3();
  expect_parse_error(s.with("t0_ns", "1000.5").text(),
                     {"\"t0_ns\" must be an integer in the int64 range", "-9223372036854775808, 9223372036854775807",
                      "got 1000.5"});
  expect_parse_error(s.with("dt_ns", "9223372036854775808").text(),
                     {"\"dt_ns\" must be an integer in the int64 range", "got 9223372036854775808"});
  expect_parse_error(s.with("order", "\"4\"").text(), {"\"order\" must be an integer", "got \"4\""});
  expect_parse_error(s.with("group", "3").text(), {"\"group\" must be a string, got 3"});
  expect_parse_error(s.with("format", "null").text(), {"\"format\" must be a string, got null"});
  expect_parse_error(s.with("control_points", "5").text(false),
                     {"\"control_points\" must be an array", "got 5"});
}

TEST(SplineIoErrors, DimOnlyForRnAndPositive) {
  expect_parse_error(SplineText::rn(3).with("dim", "0").text(), {"dim = 0 is invalid for group Rn; it must be >= 1"});
  expect_parse_error(SplineText::se3().with("dim", "3").text(), {"\"dim\" = 3 is only valid for group Rn"});
}

TEST(SplineIoErrors, WrongControlPointLengthNamesIndexAndExpectedLength) {
  expect_parse_error(SplineText::se3().with_point(2, "[0, 0, 0, 1, 0, 0]").text(),
                     {"control point 2 has 6 values; group SE3 needs 7 [qx,qy,qz,qw,tx,ty,tz]"});
  expect_parse_error(SplineText::se3().with("group", "\"SO3\"").text(),
                     {"control point 0 has 7 values; group SO3 needs 4 [qx,qy,qz,qw]"});
  expect_parse_error(SplineText::rn(3).with("dim", "2").text(),
                     {"control point 0 has 3 values; group Rn needs 2 [x1,...,x2]"});
}

TEST(SplineIoErrors, OrderOutsideTheSupportedRange) {
  expect_parse_error(SplineText::se3().with("order", "11").text(), {"order 11 is outside the supported orders [2, 10]"});
  expect_parse_error(SplineText::se3().with("order", "1").text(), {"order 1 is outside the supported orders [2, 10]"});
}

TEST(SplineIoErrors, OrderAndDimOutsideTheCompiledDispatch) {
  // Order 9 and dim 7 are valid files and load through their concrete types, but the runtime
  // dispatch only instantiates orders 2..8 and dims 1..6.
  const std::string order9 = SplineText::se3(9, 9).text();
  EXPECT_NO_THROW((io::spline_from_json<UniformSpline<SE3d, 9>>(order9)));
  expect_visit_error(order9, {"bad.json", "order 9 is not compiled into the loader; loadable orders are [2, 8]"});
  const std::string rn7 = SplineText::rn(7).text();
  EXPECT_NO_THROW((io::spline_from_json<UniformSpline<Rnd<7>, 4>>(rn7)));
  expect_visit_error(rn7, {"Rn dim 7 is not compiled into the loader; loadable dims are [1, 6]"});
}

TEST(SplineIoErrors, NonUnitQuaternionNamesTheControlPoint) {
  const std::string text = SplineText::se3().with_point(3, "[0, 0.66, 0, 0.88, 1, 2, 3]").text();
  EXPECT_NO_THROW(io::parse_spline_description(text));  // shape is fine; the group check rejects it
  expect_error<io::FormatError>([&] { io::spline_from_json<UniformSpline<SE3d, 4>>(text, "bad.json"); },
                                {"bad.json: control point 3", "norm 1.1", "norm in [1 - "});
  expect_visit_error(text, {"bad.json: control point 3", "norm 1.1"});
  expect_visit_error(SplineText::se3().with("group", "\"R3xSO3\"").with_point(1, "[0, 0, 0, 0, 1, 2, 3]").text(),
                     {"control point 1", "norm 0"});
}

TEST(SplineIoErrors, KnotSpacingMustBePositive) {
  expect_parse_error(SplineText::se3().with("dt_ns", "0").text(), {"dt_ns = 0 is invalid; the knot spacing must be > 0"});
  expect_parse_error(SplineText::se3().with("dt_ns", "-5").text(), {"dt_ns = -5 is invalid"});
}

TEST(SplineIoErrors, TooFewControlPoints) {
  expect_parse_error(SplineText::se3(6, 5).text(), {"a spline of order 6 needs at least 6 control points, got 5"});
}

TEST(SplineIoErrors, IntervalEndOverflowingInt64) {
  const std::string text = SplineText::se3().with("t0_ns", "9223372036854775500").text();
  expect_error<io::FormatError>([&] { io::spline_from_json<UniformSpline<SE3d, 4>>(text, "bad.json"); },
                                {"bad.json", "overflows int64"});
}

// measurement_gaps is optional; what a fit writes reads back the same, and every malformed entry
// is named by its index (t0 = 1000, dt = 250, 5 points of order 4: valid interval [1000, 1500] ns).
TEST(SplineIoErrors, MeasurementGapsRoundTripAndMalformedOnesAreNamed) {
  const SplineText s = SplineText::se3();
  const io::SplineDescription read = io::parse_spline_description(
      s.with("measurement_gaps", R"([{"list": "poses", "begin_ns": 1000, "end_ns": 1200},
                                     {"list": "imu", "begin_ns": 1100, "end_ns": 1500}])")
          .text());
  ASSERT_EQ(read.measurement_gaps.size(), 2u);
  EXPECT_EQ(read.measurement_gaps[1].list, "imu");
  EXPECT_EQ(read.measurement_gaps[1].begin_ns, 1100);
  EXPECT_EQ(read.measurement_gaps[1].end_ns, 1500);
  const io::SplineDescription again = io::parse_spline_description(io::format_spline_description(read));
  ASSERT_EQ(again.measurement_gaps.size(), 2u);
  for (std::size_t g = 0; g < 2; ++g) {
    EXPECT_EQ(again.measurement_gaps[g].list, read.measurement_gaps[g].list);
    EXPECT_EQ(again.measurement_gaps[g].begin_ns, read.measurement_gaps[g].begin_ns);
    EXPECT_EQ(again.measurement_gaps[g].end_ns, read.measurement_gaps[g].end_ns);
  }
  // Without gaps the key is not written (files of earlier versions read the same).
  EXPECT_EQ(io::format_spline_description(io::parse_spline_description(s.text())).find("measurement_gaps"),
            std::string::npos);

  const auto gaps = [&](const std::string& entries) { return s.with("measurement_gaps", entries).text(); };
  expect_parse_error(gaps("{}"), {"field \"measurement_gaps\" must be an array"});
  expect_parse_error(gaps("[1]"), {"measurement_gaps[0] must be an object {list, begin_ns, end_ns}"});
  expect_parse_error(gaps(R"([{"list": "poses", "begin_ns": 1000}])"),
                     {"measurement_gaps[0]: missing field \"end_ns\""});
  expect_parse_error(gaps(R"([{"list": "poses", "begin_ns": 1000, "end_ns": 1200, "why": 1}])"),
                     {"measurement_gaps[0]: unknown field \"why\"", "valid fields: list, begin_ns, end_ns"});
  expect_parse_error(gaps(R"([{"list": "poses", "begin_ns": 1000, "end_ns": 1200},
                              {"list": "poses", "begin_ns": 1300, "end_ns": 1400, "end_ns": 1450}])"),
                     {"measurement_gaps[1]: duplicate field \"end_ns\""});
  expect_parse_error(gaps(R"([{"list": "", "begin_ns": 1000, "end_ns": 1200}])"), {"measurement_gaps[0]: \"list\" is empty"});
  expect_parse_error(gaps(R"([{"list": "poses", "begin_ns": 1200, "end_ns": 1200}])"),
                     {"measurement_gaps[0]: begin_ns 1200 is not before end_ns 1200"});
  expect_parse_error(gaps(R"([{"list": "poses", "begin_ns": 1400, "end_ns": 1501}])"),
                     {"measurement_gaps[0]: [1400, 1501] ns is outside the valid interval [1000, 1500] ns"});
  expect_parse_error(gaps(R"([{"list": "poses", "begin_ns": 999, "end_ns": 1200}])"), {"outside the valid interval"});
  expect_parse_error(gaps(R"([{"list": "poses", "begin_ns": 1300, "end_ns": 1400},
                              {"list": "imu", "begin_ns": 1100, "end_ns": 1200}])"),
                     {"measurement_gaps[1]: begin_ns 1100 is before the previous gap's 1300"});
}

TEST(SplineIoErrors, RequestedTypeMustMatchTheFile) {
  const std::string se3 = SplineText::se3().text();
  expect_error<io::FormatError>([&] { io::spline_from_json<UniformSpline<SE3d, 5>>(se3, "a.json"); },
                                {"a.json: holds a spline of SE3 order 4; the requested type is SE3 order 5"});
  expect_error<io::FormatError>([&] { io::spline_from_json<SplitSpline<4>>(se3, "a.json"); },
                                {"requested type is R3xSO3 order 4"});
  expect_error<io::FormatError>([&] { io::spline_from_json<UniformSpline<Rnd<2>, 4>>(SplineText::rn(3).text()); },
                                {"Rn dim 3 order 4", "requested type is Rn dim 2 order 4"});
}

TEST(SplineIoErrors, HandBuiltDescriptionsAreValidated) {
  io::SplineDescription d;
  d.group = io::GroupKind::kSO3;
  d.order = 2;
  d.dt_ns = 1;
  d.source = "mine";
  d.control_points = {Eigen::Vector4d(0, 0, 0, 1), Eigen::Vector3d(0, 0, 0)};
  expect_error<io::FormatError>([&] { io::spline_from_description<UniformSpline<SO3d, 2>>(d); },
                                {"mine: control point 1 has 3 values; group SO3 needs 4"});
  d.control_points[1] = Eigen::Vector4d(0, std::nan(""), 0, 1);
  expect_error<io::FormatError>([&] { io::format_spline_description(d); },
                                {"control point 1, value 1 is nan", "expected a finite number"});
}

TEST(SplineIoErrors, MissingFileAndUnwritableDirectory) {
  const std::filesystem::path missing = std::filesystem::path(::testing::TempDir()) / "no_such_dir" / "x.json";
  expect_error<io::FileError>([&] { io::read_spline_description(missing); },
                              {"cannot open spline file '" + missing.string() + "'"});
  const UniformSpline<SO3d, 2> spline(0, 1, std::vector<SO3d>(2));
  expect_error<io::FileError>([&] { io::save_spline(spline, missing); }, {"cannot create", "x.json.tmp"});
}

}  // namespace
}  // namespace liespline
