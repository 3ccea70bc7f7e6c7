#include "model/expression.hpp"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <numbers>
#include <stdexcept>
#include <string>

namespace ejtune {

namespace {

class Parser {
 public:
  explicit Parser(const std::string& text) : s_(text) {}

  double parse() {
    const double v = expr();
    skip();
    if (i_ != s_.size()) error("unexpected '" + std::string(1, s_[i_]) + "'");
    if (!std::isfinite(v)) error("value is not finite");
    return v;
  }

 private:
  [[noreturn]] void error(const std::string& what) const {
    // A hostile expression can be 100 000 characters long: quote only its start.
    const std::string quoted = s_.size() > 60 ? s_.substr(0, 60) + "..." : s_;
    throw std::invalid_argument("'" + quoted + "': " + what);
  }
  // Parentheses and unary signs recurse; a bound keeps 120 000 '(' from overflowing the stack.
  struct Nesting {
    explicit Nesting(Parser& p) : p_(p) {
      if (++p_.depth_ > kMaxExpressionDepth)
        p_.error("nested deeper than " + std::to_string(kMaxExpressionDepth) + " (parentheses and signs)");
    }
    ~Nesting() { --p_.depth_; }
    Parser& p_;
  };
  void skip() {
    while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
  }
  bool take(char c) {
    skip();
    if (i_ < s_.size() && s_[i_] == c) {
      ++i_;
      return true;
    }
    return false;
  }
  double expr() {
    double v = term();
    for (;;) {
      if (take('+')) v += term();
      else if (take('-')) v -= term();
      else return v;
    }
  }
  double term() {
    double v = unary();
    for (;;) {
      if (take('*')) v *= unary();
      else if (take('/')) v /= unary();
      else return v;
    }
  }
  double unary() {
    const Nesting nesting(*this);
    if (take('-')) return -unary();
    if (take('+')) return unary();
    return primary();
  }
  double primary() {
    skip();
    if (take('(')) {
      const double v = expr();
      if (!take(')')) error("missing ')'");
      return v;
    }
    if (s_.compare(i_, 2, "pi") == 0) {
      i_ += 2;
      return std::numbers::pi;
    }
    const char* begin = s_.c_str() + i_;
    char* end = nullptr;
    const double v = std::strtod(begin, &end);
    if (end == begin)
      error(i_ < s_.size() ? "expected a number at '" + s_.substr(i_, 20) + (s_.size() - i_ > 20 ? "...'" : "'")
                           : "expected a number");
    // strtod accepts "nan" and "inf": those are not numbers a user means.
    if (!std::isfinite(v)) error("value is not finite");
    i_ += static_cast<size_t>(end - begin);
    return v;
  }

  const std::string& s_;
  size_t i_ = 0;
  int depth_ = 0;
};

}  // namespace

double evaluateExpression(const std::string& text) { return Parser(text).parse(); }

std::vector<double> evaluateList(const std::string& text) {
  std::vector<double> values;
  size_t start = 0;
  for (;;) {
    const size_t comma = text.find(',', start);
    values.push_back(evaluateExpression(text.substr(start, comma - start)));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return values;
}

}  // namespace ejtune
