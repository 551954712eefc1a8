#pragma once
// Saving and loading a spline of a known C++ type (UniformSpline<G, K>, SplitSpline<K>) in the
// "liespline-spline/1" JSON format. For a file whose type is only known at run time see
// visit_spline.hpp.
//
// Round trip: load(save(s)) has bit-identical times and control points, because doubles are
// written in their shortest round-trip form and quaternions that are unit up to rounding are
// kept as they are (SO3::from_parameters).

#include <filesystem>
#include <string>
#include <string_view>

#include "liespline/io/spline_description.hpp"
#include "liespline/io/spline_file_traits.hpp"

namespace liespline::io {

template <class Spline>
SplineDescription describe_spline(const Spline& spline) {
  return SplineFileTraits<Spline>::describe(spline);
}

/// Throws FormatError if the description is not of Spline's group, dim and order, or if a
/// control point is not a group element (naming its index).
template <class Spline>
Spline spline_from_description(const SplineDescription& description) {
  return SplineFileTraits<Spline>::build(description);
}

template <class Spline>
std::string spline_to_json(const Spline& spline) {
  return format_spline_description(describe_spline(spline));
}

template <class Spline>
Spline spline_from_json(std::string_view json_text, std::string source = "<string>") {
  return spline_from_description<Spline>(parse_spline_description(json_text, std::move(source)));
}

template <class Spline>
void save_spline(const Spline& spline, const std::filesystem::path& path) {
  write_spline_description(describe_spline(spline), path);
}

template <class Spline>
Spline load_spline(const std::filesystem::path& path) {
  return spline_from_description<Spline>(read_spline_description(path));
}

}  // namespace liespline::io
