#include "liespline/io/euroc.hpp"

#include "timed_rows.hpp"

namespace liespline::io {
namespace {

constexpr std::string_view kGroundTruthHeader =
    "#timestamp [ns],p_RS_R_x [m],p_RS_R_y [m],p_RS_R_z [m],q_RS_w [],q_RS_x [],q_RS_y [],q_RS_z [],"
    "v_RS_R_x [m s^-1],v_RS_R_y [m s^-1],v_RS_R_z [m s^-1],b_w_RS_S_x [rad s^-1],b_w_RS_S_y [rad s^-1],"
    "b_w_RS_S_z [rad s^-1],b_a_RS_S_x [m s^-2],b_a_RS_S_y [m s^-2],b_a_RS_S_z [m s^-2]";
constexpr std::string_view kImuHeader =
    "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],a_RS_S_x [m s^-2],"
    "a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]";

constexpr detail::RowFormat kGroundTruthRow{
    17, "timestamp [ns], p_RS_R_x,y,z, q_RS_w,x,y,z, v_RS_R_x,y,z, b_w_RS_S_x,y,z, b_a_RS_S_x,y,z", 0,
    TimeUnit::kNanoseconds};
constexpr detail::RowFormat kMocapRow{8, "timestamp [ns], p_RS_R_x,y,z, q_RS_w,x,y,z", 0, TimeUnit::kNanoseconds};
constexpr detail::RowFormat kImuRow{7, "timestamp [ns], w_RS_S_x,y,z, a_RS_S_x,y,z", 0, TimeUnit::kNanoseconds};

template <class Sample, class ParseRow>
void read_rows(TextLineReader& reader, const detail::RowFormat& format, const ReadOptions& options,
               ReadResult<Sample>& result, ParseRow&& parse_row);

// Shared by both readers: header check, then the row loop with the format's row parser.
template <class Sample, class ParseRow>
ReadResult<Sample> read_euroc(std::istream& in, const std::string& source, const detail::RowFormat& format,
                              std::string_view format_name, const ReadOptions& options, ParseRow&& parse_row) {
  TextLineReader reader(in, source, FieldSeparator::kComma);
  ReadResult<Sample> result;
  detail::check_optional_header(reader, format, format_name);
  read_rows(reader, format, options, result, parse_row);
  return result;
}

template <class Sample, class ParseRow>
void read_rows(TextLineReader& reader, const detail::RowFormat& format, const ReadOptions& options,
               ReadResult<Sample>& result, ParseRow&& parse_row) {
  detail::read_timed_rows(reader, format, options, result.report, [&](TimeNs t_ns) {
    if (detail::skip_non_finite_row(reader, 1, options, result.report)) return false;
    result.samples.push_back(parse_row(reader, t_ns, result.report));
    return true;
  });
}

// The pose columns both EuRoC pose layouts start with: p_RS_R_x,y,z then q_RS_w,x,y,z.
PoseSample euroc_pose(const TextLineReader& reader, TimeNs t_ns, const ReadOptions& options, ReadReport& report) {
  const Eigen::Vector3d position = detail::vector3(reader, 1, "p_RS_R_");  // errors in column order
  return {t_ns, detail::unit_quaternion(reader, 5, 6, 7, 4, options, report), position};
}

}  // namespace

ReadResult<EurocGroundTruthSample> read_euroc_ground_truth(std::istream& in, const std::string& source,
                                                           const ReadOptions& options) {
  return read_euroc<EurocGroundTruthSample>(
      in, source, kGroundTruthRow, "a EuRoC ground-truth CSV", options,
      [&](const TextLineReader& reader, TimeNs t_ns, ReadReport& report) {
        EurocGroundTruthSample s;
        const PoseSample pose = euroc_pose(reader, t_ns, options, report);
        s.t_ns = t_ns;
        s.position = pose.position;
        s.rotation = pose.rotation;
        s.velocity = detail::vector3(reader, 8, "v_RS_R_");
        s.gyro_bias = detail::vector3(reader, 11, "b_w_RS_S_");
        s.accel_bias = detail::vector3(reader, 14, "b_a_RS_S_");
        return s;
      });
}

ReadResult<EurocGroundTruthSample> read_euroc_ground_truth(const std::filesystem::path& path,
                                                           const ReadOptions& options) {
  std::ifstream in = open_text_file(path);
  return read_euroc_ground_truth(in, path.string(), options);
}

ReadResult<PoseSample> read_euroc_poses(std::istream& in, const std::string& source, const ReadOptions& options) {
  TextLineReader reader(in, source, FieldSeparator::kComma);
  if (!reader.next_line()) {
    reader.fail_at_end("empty file; expected EuRoC poses: rows of " + std::string(kMocapRow.layout) + " (mocap0) or " +
                       std::string(kGroundTruthRow.layout) + " (ground truth)");
  }
  // The header, or without one the first row, tells the layouts apart by their column count.
  const std::size_t columns = reader.fields().size();
  if (columns != kMocapRow.field_count && columns != kGroundTruthRow.field_count) {
    reader.fail(1, std::string(reader.is_comment() ? "header " : "line ") + quoted_excerpt(reader.text()) + " has " +
                       std::to_string(columns) + " columns; EuRoC poses have 8 (mocap0/data.csv: " +
                       std::string(kMocapRow.layout) + ") or 17 (state_groundtruth_estimate0/data.csv: " +
                       std::string(kGroundTruthRow.layout) + ")");
  }
  const detail::RowFormat& format = columns == kMocapRow.field_count ? kMocapRow : kGroundTruthRow;
  if (reader.is_comment()) reader.next_data_line();
  ReadResult<PoseSample> result;
  read_rows(reader, format, options, result, [&](const TextLineReader& row, TimeNs t_ns, ReadReport& report) {
    return euroc_pose(row, t_ns, options, report);
  });
  return result;
}

ReadResult<PoseSample> read_euroc_poses(const std::filesystem::path& path, const ReadOptions& options) {
  std::ifstream in = open_text_file(path);
  return read_euroc_poses(in, path.string(), options);
}

ReadResult<ImuSample> read_euroc_imu(std::istream& in, const std::string& source, const ReadOptions& options) {
  return read_euroc<ImuSample>(in, source, kImuRow, "a EuRoC IMU CSV", options,
                               [](const TextLineReader& reader, TimeNs t_ns, ReadReport&) {
                                 return ImuSample{t_ns, detail::vector3(reader, 1, "w_RS_S_"),
                                                  detail::vector3(reader, 4, "a_RS_S_")};
                               });
}

ReadResult<ImuSample> read_euroc_imu(const std::filesystem::path& path, const ReadOptions& options) {
  std::ifstream in = open_text_file(path);
  return read_euroc_imu(in, path.string(), options);
}

void write_euroc_ground_truth(std::ostream& out, std::span<const EurocGroundTruthSample> samples) {
  detail::write_samples(out, kGroundTruthHeader, samples, TimeUnit::kNanoseconds, ',',
                        [](const EurocGroundTruthSample& s) {
                          const auto q = s.rotation.parameters();  // x, y, z, w
                          Eigen::Matrix<double, 16, 1> values;
                          values << s.position, q(3), q(0), q(1), q(2), s.velocity, s.gyro_bias, s.accel_bias;
                          return values;
                        });
}

void write_euroc_ground_truth(const std::filesystem::path& path, std::span<const EurocGroundTruthSample> samples) {
  detail::write_text_file(path, [&](std::ostream& out) { write_euroc_ground_truth(out, samples); });
}

void write_euroc_imu(std::ostream& out, std::span<const ImuSample> samples) {
  detail::write_samples(out, kImuHeader, samples, TimeUnit::kNanoseconds, ',', [](const ImuSample& s) {
    Eigen::Matrix<double, 6, 1> values;
    values << s.gyro, s.accel;
    return values;
  });
}

void write_euroc_imu(const std::filesystem::path& path, std::span<const ImuSample> samples) {
  detail::write_text_file(path, [&](std::ostream& out) { write_euroc_imu(out, samples); });
}

}  // namespace liespline::io
