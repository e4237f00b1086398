#pragma once
// Java's Math.exp as HotSpot 17 computes it on x86-64 (its table-driven intrinsic, which the
// interpreter and both JIT compilers call), bit for bit: the exact mode's sigmoid uses it so
// that a network trains on the very doubles Weka's does. Written from the published
// description of the algorithm (docs/weka-mlp.md, "Java's Math.exp"); checked against the JVM
// by tests/weka/java_exp_test.cc and scripts/check_java_exp.sh.
//
// @code
//   double y = sv::JavaExp(-0.5);  // == Math.exp(-0.5) in Java, to the last bit
// @endcode

namespace sv {

/// e^x with the bits of HotSpot's Math.exp on x86-64 (NaN, infinities, overflow and
/// subnormal results included). glibc's exp differs from it in the last bit on about
/// 0.25 % of arguments.
double JavaExp(double x);

}  // namespace sv
