#include "model/expression.hpp"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <numbers>
#include <stdexcept>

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
    throw std::invalid_argument("'" + s_ + "': " + what);
  }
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
    if (end == begin) error(i_ < s_.size() ? "expected a number at '" + s_.substr(i_) + "'" : "expected a number");
    // strtod accepts "nan" and "inf": those are not numbers a user means.
    if (!std::isfinite(v)) error("value is not finite");
    i_ += static_cast<size_t>(end - begin);
    return v;
  }

  const std::string& s_;
  size_t i_ = 0;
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
