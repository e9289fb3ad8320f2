#include "dualpeg/verify/evaluate.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "dualpeg/errors.hpp"
#include "dualpeg/verify/expr.hpp"

namespace dualpeg::verify {

using namespace GiNaC;

Compiled::Compiled(const ex& e, const std::vector<symbol>& vars) { compile(e, vars); }

int Compiled::push(Op o) {
  ops_.push_back(o);
  return static_cast<int>(ops_.size()) - 1;
}

int Compiled::compile(const ex& e, const std::vector<symbol>& vars) {
  if (is_a<numeric>(e)) {
    const numeric& v = ex_to<numeric>(e);
    if (!v.is_real()) throw SolverError("cannot evaluate a complex number: " + to_text(e));
    return push({Op::Const, -1, -1, -1, v.to_double()});
  }
  if (is_a<symbol>(e)) {
    for (std::size_t i = 0; i < vars.size(); ++i)
      if (e.is_equal(vars[i])) return push({Op::Var, -1, -1, static_cast<int>(i)});
    throw SolverError("no value for the symbol " + to_text(e));
  }
  if (is_a<add>(e) || is_a<mul>(e)) {
    std::vector<ex> operands;
    for (std::size_t i = 0; i < e.nops(); ++i) operands.push_back(e.op(i));
    return compile_in_order(operands, is_a<add>(e) ? Op::Add : Op::Mul, vars);
  }
  if (is_a<power>(e)) {
    const int base = compile(e.op(0), vars);
    const ex& p = e.op(1);
    if (is_a<numeric>(p) && ex_to<numeric>(p).is_integer()) {
      const int n = ex_to<numeric>(p).to_int();
      if (n == -1) return push({Op::Inv, base});
      if (n == 2) return push({Op::Square, base});
      return push({Op::PowInt, base, -1, -1, static_cast<double>(n)});
    }
    return push({Op::Pow, base, compile(p, vars)});
  }
  if (is_a<function>(e) && e.nops() == 1) {
    const std::string name = ex_to<function>(e).get_name();
    if (name == "sin") return push({Op::Sin, compile(e.op(0), vars)});
    if (name == "cos") return push({Op::Cos, compile(e.op(0), vars)});
  }
  throw SolverError("cannot compile the expression " + to_text(e));
}

namespace {

// The sum with every term's sign flipped, built term by term (−sum may stay a
// product −1·sum).
ex negated_terms(const ex& sum) {
  ex out = 0;
  for (std::size_t i = 0; i < sum.nops(); ++i) out += -sum.op(i);
  return out;
}

// An operand's sort key, the same for x and −x: GiNaC stores (a − b)·x or
// −(b − a)·x, a − b + c or −(b − a − c), as its hash order falls (and that
// order changes from run to run with the library's load address). With
// sign-free keys both forms are evaluated in one order, and since IEEE
// rounding is symmetric in sign their values agree bit for bit.
std::string sign_free_key(const ex& x) {
  ex flipped;
  if (is_a<add>(x)) flipped = negated_terms(x);
  else if (is_a<power>(x) && is_a<add>(x.op(0))) flipped = power(negated_terms(x.op(0)), x.op(1));
  else flipped = -x;
  return std::min(to_text(x), to_text(flipped));
}

}  // namespace

// Operands summed or multiplied in the order of their printed forms, not
// GiNaC's hash order: the rounding of a double sum or product must not change
// from run to run.
int Compiled::compile_in_order(const std::vector<ex>& operands, Op::Kind kind, const std::vector<symbol>& vars) {
  std::vector<std::pair<std::string, ex>> sorted;
  for (const ex& o : operands) sorted.emplace_back(sign_free_key(o), o);
  std::stable_sort(sorted.begin(), sorted.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  int acc = compile(sorted[0].second, vars);
  for (std::size_t i = 1; i < sorted.size(); ++i) acc = push({kind, acc, compile(sorted[i].second, vars)});
  return acc;
}

void Compiled::eval(const Column* columns, std::size_t n, double* out) const {
  thread_local std::vector<Column> reg;
  if (reg.size() < ops_.size()) reg.resize(ops_.size());
  for (std::size_t i = 0; i < ops_.size(); ++i) {
    const Op& o = ops_[i];
    double* y = reg[i].data();
    const double* a = o.a >= 0 ? reg[static_cast<std::size_t>(o.a)].data() : nullptr;
    const double* b = o.b >= 0 ? reg[static_cast<std::size_t>(o.b)].data() : nullptr;
    switch (o.kind) {
      case Op::Const: std::fill(y, y + n, o.c); break;
      case Op::Var: std::copy_n(columns[static_cast<std::size_t>(o.var)].data(), n, y); break;
      case Op::Add: for (std::size_t j = 0; j < n; ++j) y[j] = a[j] + b[j]; break;
      case Op::Mul: for (std::size_t j = 0; j < n; ++j) y[j] = a[j] * b[j]; break;
      case Op::Inv: for (std::size_t j = 0; j < n; ++j) y[j] = 1.0 / a[j]; break;
      case Op::Square: for (std::size_t j = 0; j < n; ++j) y[j] = a[j] * a[j]; break;
      case Op::PowInt:
        for (std::size_t j = 0; j < n; ++j) y[j] = std::pow(a[j], static_cast<int>(o.c));
        break;
      case Op::Pow: for (std::size_t j = 0; j < n; ++j) y[j] = std::pow(a[j], b[j]); break;
      case Op::Sin: for (std::size_t j = 0; j < n; ++j) y[j] = std::sin(a[j]); break;
      case Op::Cos: for (std::size_t j = 0; j < n; ++j) y[j] = std::cos(a[j]); break;
    }
  }
  std::copy_n(reg[ops_.size() - 1].data(), n, out);
}

double Compiled::operator()(const double* values) const {
  thread_local std::vector<double> reg;
  if (reg.size() < ops_.size()) reg.resize(ops_.size());
  for (std::size_t i = 0; i < ops_.size(); ++i) {
    const Op& o = ops_[i];
    const double a = o.a >= 0 ? reg[static_cast<std::size_t>(o.a)] : 0;
    const double b = o.b >= 0 ? reg[static_cast<std::size_t>(o.b)] : 0;
    double& y = reg[i];
    switch (o.kind) {
      case Op::Const: y = o.c; break;
      case Op::Var: y = values[o.var]; break;
      case Op::Add: y = a + b; break;
      case Op::Mul: y = a * b; break;
      case Op::Inv: y = 1.0 / a; break;
      case Op::Square: y = a * a; break;
      case Op::PowInt: y = std::pow(a, static_cast<int>(o.c)); break;
      case Op::Pow: y = std::pow(a, b); break;
      case Op::Sin: y = std::sin(a); break;
      case Op::Cos: y = std::cos(a); break;
    }
  }
  return reg[ops_.size() - 1];
}

}  // namespace dualpeg::verify
