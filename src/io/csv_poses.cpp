#include "liespline/io/csv_poses.hpp"

#include <array>

#include "liespline/core/errors.hpp"
#include "named_columns.hpp"

namespace liespline::io {

ReadResult<PoseSample> read_csv_poses(std::istream& in, const std::string& source, const PoseCsvColumns& columns,
                                      const ReadOptions& options) {
  if (columns.values.size() != 7) {
    throw InvalidArgument("a pose CSV needs 7 value columns (tx, ty, tz, qx, qy, qz, qw in that order), got " +
                          std::to_string(columns.values.size()));
  }
  if (options.non_finite == NonFinitePolicy::kKeep) {
    throw InvalidArgument("NonFinitePolicy::kKeep cannot apply to poses (a pose cannot hold NaN or inf); use "
                          "kError or kSkipRow");
  }
  TextLineReader reader(in, source, FieldSeparator::kComma);
  const detail::NamedColumns named = detail::read_named_header(reader, columns.time, columns.time_unit, columns.values);
  ReadResult<PoseSample> result;
  std::array<double, 7> v;
  detail::read_timed_rows(reader, named.row_format(), options, result.report, [&](TimeNs t_ns) {
    if (!detail::read_named_values(reader, named, options, result.report, v)) return false;
    const TextField& qx_field = reader.fields()[named.value_indices[3]];
    const SO3d rotation = detail::unit_quaternion(reader, qx_field, Eigen::Vector4d(v[3], v[4], v[5], v[6]), options,
                                                  result.report);
    result.samples.push_back({t_ns, rotation, Eigen::Vector3d(v[0], v[1], v[2])});
    return true;
  });
  return result;
}

ReadResult<PoseSample> read_csv_poses(const std::filesystem::path& path, const PoseCsvColumns& columns,
                                      const ReadOptions& options) {
  std::ifstream in = detail::open_text_file(path);
  return read_csv_poses(in, path.string(), columns, options);
}

}  // namespace liespline::io
