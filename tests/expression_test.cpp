// Numbers as users type them (SPEC §8: "Vectors are comma-separated and accept pi
// expressions: --qd=pi/4,0,pi/2"). Oracle: ordinary arithmetic with std::numbers::pi.
#include <gtest/gtest.h>

#include <numbers>
#include <stdexcept>

#include "model/expression.hpp"

namespace ejtune {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(Expression, NumbersAndPi) {
  EXPECT_EQ(evaluateExpression("0"), 0.0);
  EXPECT_EQ(evaluateExpression("600"), 600.0);
  EXPECT_EQ(evaluateExpression("1e-3"), 1e-3);
  EXPECT_EQ(evaluateExpression("2.5E2"), 250.0);
  EXPECT_EQ(evaluateExpression(".5"), 0.5);
  EXPECT_EQ(evaluateExpression("pi"), kPi);
  EXPECT_EQ(evaluateExpression("pi/4"), kPi / 4);
  EXPECT_EQ(evaluateExpression("-pi/2"), -kPi / 2);
  EXPECT_EQ(evaluateExpression("2*pi/3"), 2 * kPi / 3);
  EXPECT_EQ(evaluateExpression(" 3 * pi / 4 "), 3 * kPi / 4);
  EXPECT_EQ(evaluateExpression("1/400"), 1.0 / 400);
}

TEST(Expression, PrecedenceAssociativityAndSigns) {
  EXPECT_EQ(evaluateExpression("1+2*3"), 7.0);
  EXPECT_EQ(evaluateExpression("(1+2)*3"), 9.0);
  EXPECT_EQ(evaluateExpression("(1+2)/3"), 1.0);
  EXPECT_EQ(evaluateExpression("8/4/2"), 1.0);  // left to right
  EXPECT_EQ(evaluateExpression("8-4-2"), 2.0);
  EXPECT_EQ(evaluateExpression("2*-3"), -6.0);
  EXPECT_EQ(evaluateExpression("--2"), 2.0);
  EXPECT_EQ(evaluateExpression("+pi"), kPi);
  EXPECT_EQ(evaluateExpression("-(pi-1)"), 1 - kPi);
  EXPECT_EQ(evaluateExpression("((pi))"), kPi);
}

TEST(Expression, Lists) {
  const std::vector<double> qd = evaluateList("pi/4,0,pi/2");
  ASSERT_EQ(qd.size(), 3u);
  EXPECT_EQ(qd[0], kPi / 4);
  EXPECT_EQ(qd[1], 0.0);
  EXPECT_EQ(qd[2], kPi / 2);
  EXPECT_EQ(evaluateList("-pi/2, 0 ,0"), (std::vector<double>{-kPi / 2, 0, 0}));
  EXPECT_EQ(evaluateList("14210"), (std::vector<double>{14210}));
}

TEST(Expression, BadInputIsRejected) {
  for (const char* text : {"", " ", "pi/", "*2", "1+", "(1+2", "1+2)", "2pi", "pi pi", "1 2", "abc", "p",
                           "1e", "nan", "inf", "-inf", "1/0", "-1/0", "0/0", "1e999", "pi/4,0", "1;2"}) {
    EXPECT_THROW(evaluateExpression(text), std::invalid_argument) << "'" << text << "'";
  }
  for (const char* text : {"pi/4,,0", ",1", "1,", "1,pi/", "1,nan"})
    EXPECT_THROW(evaluateList(text), std::invalid_argument) << "'" << text << "'";
}

TEST(Expression, MessageQuotesTheText) {
  try {
    evaluateExpression("pi/");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("pi/"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ejtune
