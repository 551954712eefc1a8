#pragma once
// liespline.read_tum_trajectory, read_euroc_ground_truth, read_euroc_imu, read_imu_noise.

#include <pybind11/pybind11.h>

#include "liespline/io/imu_noise.hpp"

namespace liespline::python {

void bind_readers(pybind11::module_& m);

/// The noise model as read_imu_noise returns it (and fit_trajectory's imu_options['noise'] takes it).
pybind11::dict imu_noise_dict(const io::ImuNoise& noise);

}  // namespace liespline::python
