#pragma once
// The parameter blocks of a residual as a compile-time list of groups, e.g.
//   BlockLayout<SO3d, SO3d, SO3d, SO3d, R3d>   (four rotation control points and a bias).
// Each block is stored in its group's parameter layout (SO3 [qx,qy,qz,qw], SE3 [q, t], Rn [x]);
// an analytic residual reports one Jacobian over the concatenated tangents of all blocks
// (right perturbation X·Exp(δ) for groups, plain δ for R^n), in layout order.

#include <array>
#include <cstddef>
#include <type_traits>
#include <utility>

#include "liespline/groups/lie_group.hpp"

namespace liespline {

template <LieGroup... Blocks>
struct BlockLayout {
  static constexpr int count = static_cast<int>(sizeof...(Blocks));
  static constexpr std::array<int, sizeof...(Blocks)> ambient_sizes{Blocks::num_parameters...};
  static constexpr std::array<int, sizeof...(Blocks)> tangent_sizes{Blocks::DoF...};
  static constexpr int tangent_size = (0 + ... + Blocks::DoF);
  /// Column of block b's tangent in the concatenated tangent.
  static constexpr std::array<int, sizeof...(Blocks)> tangent_offsets = [] {
    std::array<int, sizeof...(Blocks)> offsets{};
    int sum = 0;
    for (std::size_t b = 0; b < offsets.size(); ++b) {
      offsets[b] = sum;
      sum += tangent_sizes[b];
    }
    return offsets;
  }();

  /// Calls f.template operator()<b, Group>() for every block b.
  template <class F>
  static void for_each(F&& f) {
    [&]<std::size_t... I>(std::index_sequence<I...>) {
      (f.template operator()<static_cast<int>(I), Blocks>(), ...);
    }(std::index_sequence_for<Blocks...>{});
  }
};

namespace detail {

template <class... Layouts>
struct Concat;
template <>
struct Concat<> {
  using type = BlockLayout<>;
};
template <class... A>
struct Concat<BlockLayout<A...>> {
  using type = BlockLayout<A...>;
};
template <class... A, class... B, class... Rest>
struct Concat<BlockLayout<A...>, BlockLayout<B...>, Rest...> {
  using type = typename Concat<BlockLayout<A..., B...>, Rest...>::type;
};

template <class G, int N>
struct Repeat {
  using type = typename Concat<BlockLayout<G>, typename Repeat<G, N - 1>::type>::type;
};
template <class G>
struct Repeat<G, 0> {
  using type = BlockLayout<>;
};

}  // namespace detail

template <class... Layouts>
using ConcatLayouts = typename detail::Concat<Layouts...>::type;

/// N blocks of group G (the control points of one spline segment).
template <LieGroup G, int N>
using RepeatedBlocks = typename detail::Repeat<G, N>::type;

/// Layout L if the block is estimated, nothing otherwise.
template <bool Estimated, class L>
using OptionalBlocks = std::conditional_t<Estimated, L, BlockLayout<>>;

}  // namespace liespline
