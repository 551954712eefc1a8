#include "liespline/io/csv_imu.hpp"

#include "named_columns.hpp"

namespace liespline::io {

ReadResult<ImuSample> read_csv_imu(std::istream& in, const std::string& source, const ImuCsvColumns& columns,
                                   const ReadOptions& options) {
  using detail::Quantity;
  constexpr std::array kQuantities = {Quantity::kAngularRate,  Quantity::kAngularRate,  Quantity::kAngularRate,
                                      Quantity::kAcceleration, Quantity::kAcceleration, Quantity::kAcceleration};
  return detail::read_named_samples<ImuSample>(
      in, source, "an IMU CSV", "gyro x, y, z, accel x, y, z", columns.time, columns.time_unit, columns.values,
      kQuantities, options,
      [](const TextLineReader&, const detail::NamedColumns&, TimeNs t_ns, const std::array<double, 6>& v, ReadReport&) {
        return ImuSample{t_ns, Eigen::Vector3d(v[0], v[1], v[2]), Eigen::Vector3d(v[3], v[4], v[5])};
      });
}

ReadResult<ImuSample> read_csv_imu(const std::filesystem::path& path, const ImuCsvColumns& columns,
                                   const ReadOptions& options) {
  std::ifstream in = open_text_file(path);
  return read_csv_imu(in, path.string(), columns, options);
}

}  // namespace liespline::io
