#pragma once
// TUM RGB-D trajectory files: one pose a line, "timestamp tx ty tz qx qy qz qw", separated by
// spaces or tabs; timestamp in seconds (read exactly into int64 ns), position in metres,
// quaternion Hamilton with w last. Lines starting with '#' are comments.
//
// The writer prints the time with 9 decimals and values with 17 significant digits, so
// read(write(samples)) reproduces times and values bit for bit.

#include <filesystem>
#include <istream>
#include <ostream>
#include <span>
#include <string>

#include "liespline/io/read_options.hpp"
#include "liespline/io/trajectory_samples.hpp"

namespace liespline::io {

/// Throws TextFormatError (source:line:column, text, expectation) for malformed numbers, a wrong
/// column count, non-finite values, times not strictly increasing (naming both lines; equal
/// times follow options.duplicates), a quaternion beyond options.quaternion_norm_tolerance, or
/// an input without poses. FileError if the file cannot be read.
ReadResult<PoseSample> read_tum_trajectory(std::istream& in, const std::string& source,
                                           const ReadOptions& options = {});
ReadResult<PoseSample> read_tum_trajectory(const std::filesystem::path& path, const ReadOptions& options = {});

/// Writes a "# timestamp tx ty tz qx qy qz qw" header and one line per sample. Throws
/// InvalidArgument (naming the sample) for times not strictly increasing or non-finite
/// positions; FileError if the file cannot be written (no partial file is left).
void write_tum_trajectory(std::ostream& out, std::span<const PoseSample> samples);
void write_tum_trajectory(const std::filesystem::path& path, std::span<const PoseSample> samples);

}  // namespace liespline::io
