#pragma once
// Runtime dispatch from a spline file to the C++ spline type it holds. The set of loadable types
// is one compile-time list (every group × orders kMinLoadableOrder..kMaxLoadableOrder, Rn for
// dims kMinLoadableRnDim..kMaxLoadableRnDim); visit_spline builds the one that matches and calls
// a generic callable with it:
//
//   io::visit_spline(io::read_spline_description("a.json"), [](const auto& spline) { ... });
//
// Each entry of the list instantiates the callable once, so the list is bounded to keep
// compile times reasonable; other orders and dims load through load_spline<Spline>.

#include <optional>
#include <string>
#include <type_traits>
#include <utility>

#include "liespline/io/spline_io.hpp"

namespace liespline::io {

inline constexpr int kMinLoadableOrder = 2;
inline constexpr int kMaxLoadableOrder = 8;
inline constexpr int kMinLoadableRnDim = 1;
inline constexpr int kMaxLoadableRnDim = 6;

template <class... Splines>
struct SplineTypeList {};

namespace detail {

template <class... A, class... B>
SplineTypeList<A..., B...> operator+(SplineTypeList<A...>, SplineTypeList<B...>);

template <int K, int... Dims>
SplineTypeList<UniformSpline<SO3d, K>, UniformSpline<SE3d, K>, SplitSpline<K>,
               UniformSpline<Rnd<kMinLoadableRnDim + Dims>, K>...>
splines_of_order(std::integer_sequence<int, Dims...>);

template <int... Orders>
auto loadable_splines(std::integer_sequence<int, Orders...>)
    -> decltype((SplineTypeList<>{} + ... +
                 splines_of_order<kMinLoadableOrder + Orders>(
                     std::make_integer_sequence<int, kMaxLoadableRnDim - kMinLoadableRnDim + 1>{})));

template <class Spline>
bool describes(const SplineDescription& d) {
  using Traits = SplineFileTraits<Spline>;
  return d.group == Traits::group && d.dim == Traits::dim && d.order == Traits::order;
}

[[noreturn]] inline void throw_not_loadable(const SplineDescription& d) {
  validate(d);  // a malformed description gets its specific message first
  std::string what = d.source + ": ";
  if (d.order < kMinLoadableOrder || d.order > kMaxLoadableOrder) {
    what += "order " + std::to_string(d.order) + " is not compiled into the loader; loadable orders are [" +
            std::to_string(kMinLoadableOrder) + ", " + std::to_string(kMaxLoadableOrder) + "]";
  } else {
    what += "Rn dim " + std::to_string(d.dim) + " is not compiled into the loader; loadable dims are [" +
            std::to_string(kMinLoadableRnDim) + ", " + std::to_string(kMaxLoadableRnDim) + "]";
  }
  throw FormatError(what + " (load_spline<Spline> reads any order the core supports)");
}

template <class Spline, class F>
decltype(auto) build_and_call(const SplineDescription& d, F& f) {
  const Spline spline = spline_from_description<Spline>(d);
  return f(spline);
}

template <class F, class... Splines>
auto visit_in(SplineTypeList<Splines...>, const SplineDescription& d, F& f) {
  using Result = std::common_type_t<std::invoke_result_t<F&, const Splines&>...>;
  if constexpr (std::is_void_v<Result>) {
    const bool found = ((describes<Splines>(d) ? (build_and_call<Splines>(d, f), true) : false) || ...);
    if (!found) throw_not_loadable(d);
  } else {
    std::optional<Result> result;
    ((describes<Splines>(d) ? (result.emplace(build_and_call<Splines>(d, f)), true) : false) || ...);
    if (!result) throw_not_loadable(d);
    return std::move(*result);
  }
}

}  // namespace detail

/// Every spline type visit_spline can build.
using LoadableSplines = decltype(detail::loadable_splines(
    std::make_integer_sequence<int, kMaxLoadableOrder - kMinLoadableOrder + 1>{}));

/// Builds the spline the description holds and returns f(spline). f must accept every type in
/// LoadableSplines (a generic lambda) and return the same type for all (or void). Throws
/// FormatError for an invalid description, an invalid control point, or a (group, order, dim)
/// outside the list, naming the loadable range.
template <class F>
auto visit_spline(const SplineDescription& description, F&& f) {
  return detail::visit_in(LoadableSplines{}, description, f);
}

}  // namespace liespline::io
