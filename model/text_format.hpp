// How numbers and vectors read in reports, progress lines and pages: the one formatting module
// (every layer may use it; it lives in the lowest).
#pragma once

#include <string>

#include <Eigen/Dense>

namespace ejtune {

/// A number with `digits` significant digits ("–" for NaN, "∞" / "−∞" for infinities).
std::string formatNumber(double value, int digits = 4);

/// "[v0, v1, ...]" with six significant digits (the stream's default), for reports and logs.
std::string vectorText(const Eigen::VectorXd& v);

/// "v0, v1, ..." each with formatNumber(·, digits), for tables and captions.
std::string numberList(const Eigen::VectorXd& v, int digits = 4);

}  // namespace ejtune
