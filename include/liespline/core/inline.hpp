#pragma once
// LIESPLINE_FLATTEN marks the few hot entry points (one segment evaluation, one segment's
// Jacobians): everything they call is inlined into them. At -O2 GCC otherwise keeps Eigen's
// fixed-size assignment loops as separate calls (about 20% more instructions for a Jacobian
// evaluation, measured with callgrind). It changes no result, only code layout, so it is left
// out where speed is not the point and compile time is: unoptimised and sanitizer builds.

#if (defined(__GNUC__) || defined(__clang__)) && defined(__OPTIMIZE__) && !defined(__SANITIZE_ADDRESS__)
#define LIESPLINE_FLATTEN [[gnu::flatten]]
#else
#define LIESPLINE_FLATTEN
#endif
