#include "liespline/io/csv_poses.hpp"

#include "named_columns.hpp"

namespace liespline::io {

ReadResult<PoseSample> read_csv_poses(std::istream& in, const std::string& source, const PoseCsvColumns& columns,
                                      const ReadOptions& options) {
  using detail::Quantity;
  constexpr std::array kQuantities = {Quantity::kLength,        Quantity::kLength,        Quantity::kLength,
                                      Quantity::kDimensionless, Quantity::kDimensionless, Quantity::kDimensionless,
                                      Quantity::kDimensionless};
  return detail::read_named_samples<PoseSample>(
      in, source, "a pose CSV", "tx, ty, tz, qx, qy, qz, qw", columns.time, columns.time_unit, columns.values,
      kQuantities, options,
      [&](const TextLineReader& reader, const detail::NamedColumns& named, TimeNs t_ns, const std::array<double, 7>& v,
          ReadReport& report) {
        const TextField& qx_field = reader.fields()[named.value_indices[3]];
        const SO3d rotation =
            detail::unit_quaternion(reader, qx_field, Eigen::Vector4d(v[3], v[4], v[5], v[6]), options, report);
        return PoseSample{t_ns, rotation, Eigen::Vector3d(v[0], v[1], v[2])};
      });
}

ReadResult<PoseSample> read_csv_poses(const std::filesystem::path& path, const PoseCsvColumns& columns,
                                      const ReadOptions& options) {
  std::ifstream in = open_text_file(path);
  return read_csv_poses(in, path.string(), columns, options);
}

}  // namespace liespline::io
