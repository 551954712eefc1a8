#pragma once
// Typed exceptions of liespline. Every message names the offending value and the valid range,
// so that a user can fix the input without reading our source.

#include <cstdint>
#include <stdexcept>
#include <string>

namespace liespline {

/// Base class of every exception liespline throws.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// An argument is outside what the function accepts (NaN, Δt ≤ 0, too few control points, ...).
class InvalidArgument : public Error {
 public:
  using Error::Error;
};

/// A control point is not an element of its group (NaN, quaternion far from unit norm, ...).
class InvalidControlPoint : public InvalidArgument {
 public:
  using InvalidArgument::InvalidArgument;
};

/// An evaluation time lies outside the spline's valid interval [t_min, t_max].
class OutOfRange : public Error {
 public:
  OutOfRange(std::int64_t t_ns, std::int64_t t_min_ns, std::int64_t t_max_ns)
      : Error("time " + std::to_string(t_ns) + " ns is outside the valid interval [" +
              std::to_string(t_min_ns) + ", " + std::to_string(t_max_ns) + "] ns"),
        t_ns_(t_ns), t_min_ns_(t_min_ns), t_max_ns_(t_max_ns) {}
  std::int64_t time_ns() const { return t_ns_; }
  std::int64_t t_min_ns() const { return t_min_ns_; }
  std::int64_t t_max_ns() const { return t_max_ns_; }

 private:
  std::int64_t t_ns_, t_min_ns_, t_max_ns_;
};

}  // namespace liespline
