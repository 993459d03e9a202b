#pragma once
/// \file Expression.h
/// A number of an attribute file, written either as a literal or as a formula in the model
/// coordinates x, y, z (muparser syntax: + - * / ^, sin, exp, sqrt, ..., the constants pi
/// and e), with the place in the file it came from.

#include <memory>
#include <string>

#include "attrib/Diagnostics.h"
#include "common/Vec.h"

namespace galm::attrib {

/// A constant or a formula in x, y, z. Cheap to copy (the compiled formula is shared).
/// Evaluation is thread-safe: the copies of a formula share one evaluator, and their
/// evaluations take turns (a constant's need none).
class Expression {
 public:
  /// The constant 0 with no source (for default-constructed records).
  Expression();
  /// A constant, e.g. from a YAML number.
  static Expression constant(double value, const std::string& text, const SourceMark& mark);
  /// Parses `text`: a number, or a formula in x, y, z. Throws Error(Input) located at
  /// `mark` with the parser's reason if the formula does not parse.
  static Expression parse(const std::string& text, const SourceMark& mark);

  /// Value at point p (may be non-finite: callers validate).
  double evaluate(const Vec3& p) const;
  /// True if the value does not depend on x, y, z.
  bool isConstant() const { return !formula_; }
  /// The text as written in the file.
  const std::string& text() const { return text_; }
  /// Where it was written.
  const SourceMark& mark() const { return mark_; }

 private:
  struct Formula;
  std::string text_;
  SourceMark mark_;
  double value_ = 0.0;                 // the value if constant
  std::shared_ptr<Formula> formula_;   // null if constant
};

}  // namespace galm::attrib
