#include "model/text_format.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace ejtune {

std::string formatNumber(double value, int digits) {
  if (std::isnan(value)) return "–";
  if (std::isinf(value)) return value > 0 ? "∞" : "−∞";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, value);
  return buf;
}

std::string vectorText(const Eigen::VectorXd& v) {
  std::ostringstream s;
  s.precision(6);
  s << "[";
  for (int i = 0; i < v.size(); ++i) s << (i ? ", " : "") << v[i];
  return s.str() + "]";
}

std::string numberList(const Eigen::VectorXd& v, int digits) {
  std::string s;
  for (int i = 0; i < v.size(); ++i) s += (i ? ", " : "") + formatNumber(v[i], digits);
  return s;
}

}  // namespace ejtune
