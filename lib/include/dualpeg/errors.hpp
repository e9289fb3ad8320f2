// dualpeg — the two kinds of failure a caller must tell apart.
//
// InputError: the caller gave something the model refuses (a field out of its
// domain, a mode the geometry cannot have, a malformed file). The CLI prints the
// message on stderr and exits with status 2; Python raises ValueError.
// SolverError: the input was fine but a numerical method failed (an optimizer
// did not converge, a system was singular where the theory says it cannot be).
// The CLI exits with status 3. Neither is ever turned into a number.
//
// An InputError about one input carries it as a field: the library's neutral
// name ("box_points", "bounds.kx", "error_box.eps"), never a front end's
// spelling of it. what() shows that name; each front end keeps one table
// from the name to its own spelling (the command line's flags, Python's
// keyword arguments, a file's keys) and shows the message with it (spelled):
//   throw InputError(Field{"box_points"}, " must be between 2 and 50 (got 1)");
//   what()                                         "box_points must be between 2 and 50 (got 1)"
//   spelled(e, {{"box_points", "--box-points"}})   "--box-points must be between 2 and 50 (got 1)"
// The name may stand inside the message too (InputError(before, Field, rest)).
// A message naming no single input (or naming it by a front end's own code,
// which passes its spelling in) is message-only, as before.
#pragma once

#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

namespace dualpeg {

// The library's name of an input, as InputError's field.
struct Field {
  std::string name;
};

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;  // a message naming no single input
  // `rest` is the message after the field's name, with its own separator
  // (" must be ...", ": ..."): what() is field + rest.
  InputError(Field field, std::string rest) : InputError("", std::move(field), std::move(rest)) {}
  // what() is before + field + rest.
  InputError(std::string before, Field field, std::string rest)
      : std::runtime_error(before + field.name + rest),
        before_(std::move(before)),
        field_(std::move(field.name)),
        rest_(std::move(rest)) {}
  const std::string& field() const noexcept { return field_; }  // "" when the message names none
  // The message with the field named `spelling` (what() when there is no field).
  std::string spelled_as(std::string_view spelling) const {
    return field_.empty() ? std::string(what()) : before_ + std::string(spelling) + rest_;
  }

 private:
  std::string before_, field_, rest_;
};

class SolverError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The answer leaves the model's domain (insertion.hpp: a tip corner touching
// above the mouths' plane, where no wall or face is): no solver failed, the
// model does not cover what the parts do next. A SolverError for the callers
// that only tell solved from not; the command line says "outside the model".
class ModelLimitError : public SolverError {
 public:
  using SolverError::SolverError;
};

// One row of a front end's table: the library's field name and the front end's spelling.
struct FieldSpelling {
  std::string_view field, spelling;
};

// The message with the field spelled as `table` spells it; what() when the
// error has no field or the table has no row for it.
inline std::string spelled(const InputError& e, std::span<const FieldSpelling> table) {
  if (!e.field().empty())
    for (const FieldSpelling& row : table)
      if (row.field == e.field()) return e.spelled_as(row.spelling);
  return e.what();
}

}  // namespace dualpeg
