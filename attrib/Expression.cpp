#include "attrib/Expression.h"

#include <muParser.h>

#include <cmath>
#include <cstdlib>
#include <mutex>

#include "common/Error.h"

namespace galm::attrib {

// The parser keeps pointers to x, y, z: they live beside it on the heap, so copies of an
// Expression share both and the pointers stay valid.
struct Expression::Formula {
  mu::Parser parser;
  double x = 0, y = 0, z = 0;  // the parser's variables: an evaluation writes them
  std::mutex evaluating;        // so evaluations of one formula take turns
};

Expression::Expression() = default;

Expression Expression::constant(double value, const std::string& text, const SourceMark& mark) {
  Expression e;
  e.text_ = text;
  e.mark_ = mark;
  e.value_ = value;
  return e;
}

namespace {

// A plain number, as strtod reads it in full (no trailing text).
bool parseNumber(const std::string& text, double& value) {
  if (text.empty()) return false;
  const char* begin = text.c_str();
  char* end = nullptr;
  value = std::strtod(begin, &end);
  while (end && (*end == ' ' || *end == '\t')) ++end;
  return end && *end == '\0' && end != begin;
}

}  // namespace

Expression Expression::parse(const std::string& text, const SourceMark& mark) {
  double value = 0;
  if (parseNumber(text, value)) return constant(value, text, mark);
  auto formula = std::make_shared<Formula>();
  try {
    formula->parser.DefineVar("x", &formula->x);
    formula->parser.DefineVar("y", &formula->y);
    formula->parser.DefineVar("z", &formula->z);
    formula->parser.DefineConst("pi", M_PI);
    formula->parser.DefineConst("e", M_E);
    formula->parser.SetExpr(text);
    // muparser checks the syntax lazily, at the first evaluation: force it now so that a
    // bad formula is reported while reading the file, not in the middle of meshing.
    formula->parser.Eval();
    if (formula->parser.GetUsedVar().empty()) {
      // A formula without x, y, z (e.g. "1/3") is a constant.
      return constant(formula->parser.Eval(), text, mark);
    }
  } catch (const mu::Parser::exception_type& e) {
    throw Error(ErrorKind::Input, mark.str() + ": cannot parse expression '" + text +
                                      "': " + e.GetMsg());
  }
  Expression e;
  e.text_ = text;
  e.mark_ = mark;
  e.formula_ = std::move(formula);
  return e;
}

double Expression::evaluate(const Vec3& p) const {
  if (!formula_) return value_;
  const std::lock_guard lock(formula_->evaluating);
  formula_->x = p.x();
  formula_->y = p.y();
  formula_->z = p.z();
  try {
    return formula_->parser.Eval();
  } catch (const mu::Parser::exception_type&) {
    // Parsed fine but failed at this point: report it as a non-finite value.
    return std::nan("");
  }
}

}  // namespace galm::attrib
