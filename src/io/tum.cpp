#include "liespline/io/tum.hpp"

#include "timed_rows.hpp"

namespace liespline::io {
namespace {

constexpr detail::RowFormat kTumRow{8, "timestamp tx ty tz qx qy qz qw (seconds, metres, quaternion w last)", 0,
                                    TimeUnit::kSeconds};

}  // namespace

ReadResult<PoseSample> read_tum_trajectory(std::istream& in, const std::string& source, const ReadOptions& options) {
  TextLineReader reader(in, source, FieldSeparator::kWhitespace);
  ReadResult<PoseSample> result;
  detail::read_timed_rows(reader, kTumRow, options, result.report, [&](TimeNs t_ns) {
    if (detail::skip_non_finite_row(reader, 1, options, result.report)) return false;
    const Eigen::Vector3d position = detail::vector3(reader, 1, "t");
    result.samples.push_back({t_ns, detail::unit_quaternion(reader, 4, 5, 6, 7, options, result.report), position});
    return true;
  });
  return result;
}

ReadResult<PoseSample> read_tum_trajectory(const std::filesystem::path& path, const ReadOptions& options) {
  std::ifstream in = open_text_file(path);
  return read_tum_trajectory(in, path.string(), options);
}

void write_tum_trajectory(std::ostream& out, std::span<const PoseSample> samples) {
  detail::write_samples(out, "# timestamp tx ty tz qx qy qz qw", samples, TimeUnit::kSeconds, ' ',
                        [](const PoseSample& s) {
                          Eigen::Matrix<double, 7, 1> values;
                          values << s.position, s.rotation.parameters();
                          return values;
                        });
}

void write_tum_trajectory(const std::filesystem::path& path, std::span<const PoseSample> samples) {
  detail::write_text_file(path, [&](std::ostream& out) { write_tum_trajectory(out, samples); });
}

}  // namespace liespline::io
