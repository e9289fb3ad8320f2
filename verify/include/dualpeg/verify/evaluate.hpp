// dualpeg verify — the one expression compiler: a GiNaC expression turned into
// a tape of double operations, evaluated at one point or at a block of points.
//
// What it is for: the numeric cross-check evaluates each closed form at 10^4
// geometries, and the sampled claims (least, wedging) their conditions at
// hundreds of points; subs() + evalf() would cost microseconds per point, the
// tape a few nanoseconds per operation.
//
// Handles sums, products, integer and real powers, numbers, sin and cos;
// throws SolverError for anything else and for a symbol not in `vars`. Sums
// and products are evaluated in the printer's order of their operands (not
// GiNaC's hash order), by keys that ignore an operand's sign, so the rounding
// is the same in every run: GiNaC's hash order, and with it where a sign sits
// ((a − b)·x or −(b − a)·x), changes with the library's load address.
//
// Typical use:
//   Compiled f(parse_expr("mu*(Sp - d)", "cond"), {s.mu, s.Sp, s.d});
//   double v = f(std::array{0.2, 30.0, 10.0}.data());        // one point
//   std::array<Compiled::Column, 3> cols = ...;  f.eval(cols.data(), n, out);  // a block
#pragma once

#include <ginac/ginac.h>

#include <array>
#include <cstddef>
#include <vector>

namespace dualpeg::verify {

class Compiled {
 public:
  static constexpr std::size_t kBlock = 128;  // points per block of eval()
  using Column = std::array<double, kBlock>;  // one variable's values at a block of points

  Compiled() = default;
  // `vars` fixes the order of the arguments: values[i] (or columns[i]) is vars[i].
  Compiled(const GiNaC::ex& e, const std::vector<GiNaC::symbol>& vars);

  // The expression at one point.
  double operator()(const double* values) const;
  // out[j] = the expression at point j, j < n ≤ kBlock; columns[i] holds vars[i].
  void eval(const Column* columns, std::size_t n, double* out) const;

 private:
  struct Op {
    enum Kind { Const, Var, Add, Mul, Inv, Square, PowInt, Pow, Sin, Cos } kind;
    int a = -1, b = -1, var = -1;  // operands: earlier ops; var: the argument index
    double c = 0;                  // Const: the value; PowInt: the exponent
  };
  std::vector<Op> ops_;
  int compile(const GiNaC::ex& e, const std::vector<GiNaC::symbol>& vars);
  int compile_in_order(const std::vector<GiNaC::ex>& operands, Op::Kind kind,
                       const std::vector<GiNaC::symbol>& vars);
  int push(Op o);
};

}  // namespace dualpeg::verify
