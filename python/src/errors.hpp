#pragma once
// Python exceptions for liespline's C++ exceptions, with the C++ messages unchanged:
//
//   liespline.Error(Exception)                         liespline::Error
//   ├── InvalidArgumentError(Error, ValueError)        InvalidArgument (bad shapes and values too)
//   │   └── InvalidControlPointError                   InvalidControlPoint
//   ├── OutOfRangeError(Error, ValueError)             OutOfRange: .t_ns, .t_min_ns, .t_max_ns, .index
//   ├── FormatError(Error, ValueError)                 io::FormatError (.source, .line, .column
//   │                                                  for text files, else None)
//   └── FileError(Error, OSError)                      io::FileError
//
// Every class but the base is also a built-in (ValueError or OSError), so callers that do not
// know liespline still catch what they expect.

#include <cstddef>

#include <pybind11/pybind11.h>

#include "liespline/core/errors.hpp"

namespace liespline::python {

/// OutOfRange for the timestamp at `index` of a vectorised call.
class TimeOutOfRange : public OutOfRange {
 public:
  TimeOutOfRange(std::size_t index, std::int64_t t_ns, std::int64_t t_min_ns, std::int64_t t_max_ns)
      : OutOfRange(t_ns, t_min_ns, t_max_ns), index_(index) {}
  std::size_t index() const { return index_; }

 private:
  std::size_t index_;
};

/// Creates the exception classes in m and installs the translator.
void register_exceptions(pybind11::module_& m);

}  // namespace liespline::python
