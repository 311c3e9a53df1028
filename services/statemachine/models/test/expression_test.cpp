#include "edl/sm/expression.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <string>

namespace edl::sm {
namespace {

// x=2, y=3, z=0, radar.locked=1, mach=4.5
const std::map<std::string, std::size_t, std::less<>> kSlots = {
    {"x", 0}, {"y", 1}, {"z", 2}, {"radar.locked", 3}, {"mach", 4}, {"nan", 5}};

VariableResolver Resolver() {
  return [](std::string_view n) -> std::optional<std::size_t> {
    const auto it = kSlots.find(n);
    if (it == kSlots.end()) return std::nullopt;
    return it->second;
  };
}

Variables Vars() { return {2.0, 3.0, 0.0, 1.0, 4.5, std::numeric_limits<double>::quiet_NaN()}; }

double Eval(std::string_view text) { return Expression::Parse(text, Resolver()).Evaluate(Vars()); }

ParseError ErrorOf(std::string_view text) {
  try {
    Expression::Parse(text, Resolver());
  } catch (const ParseError& e) {
    return e;
  }
  ADD_FAILURE() << "no ParseError for: " << text;
  return ParseError(0, "none");
}

TEST(ExpressionNominal, Literals) {
  EXPECT_DOUBLE_EQ(Eval("42"), 42.0);
  EXPECT_DOUBLE_EQ(Eval("1e-3"), 1e-3);
  EXPECT_DOUBLE_EQ(Eval("2.5E+2"), 250.0);
  EXPECT_DOUBLE_EQ(Eval(".5"), 0.5);
  EXPECT_DOUBLE_EQ(Eval("3."), 3.0);
  EXPECT_DOUBLE_EQ(Eval("true"), 1.0);
  EXPECT_DOUBLE_EQ(Eval("false"), 0.0);
}

TEST(ExpressionNominal, ArithmeticPrecedenceAndAssociativity) {
  EXPECT_DOUBLE_EQ(Eval("1 + 2 * 3"), 7.0);
  EXPECT_DOUBLE_EQ(Eval("(1 + 2) * 3"), 9.0);
  EXPECT_DOUBLE_EQ(Eval("10 - 4 - 3"), 3.0);   // (10-4)-3, not 10-(4-3)=9
  EXPECT_DOUBLE_EQ(Eval("64 / 4 / 2"), 8.0);   // (64/4)/2, not 64/(4/2)=32
  EXPECT_DOUBLE_EQ(Eval("2 * 3 / 4"), 1.5);
  EXPECT_DOUBLE_EQ(Eval("1 - 2 + 3"), 2.0);    // (1-2)+3
  EXPECT_DOUBLE_EQ(Eval("-2 * 3"), -6.0);
  EXPECT_DOUBLE_EQ(Eval("2 * -3"), -6.0);
  EXPECT_DOUBLE_EQ(Eval("- -2"), 2.0);
  EXPECT_DOUBLE_EQ(Eval("-x + y * 2"), 4.0);   // -2 + 6
  EXPECT_DOUBLE_EQ(Eval("1e-3 * 1000 + .5"), 1.5);
}

TEST(ExpressionNominal, EveryComparisonOperator) {
  EXPECT_EQ(Eval("x < y"), 1.0);
  EXPECT_EQ(Eval("y < x"), 0.0);
  EXPECT_EQ(Eval("x < x"), 0.0);
  EXPECT_EQ(Eval("x <= x"), 1.0);
  EXPECT_EQ(Eval("y <= x"), 0.0);
  EXPECT_EQ(Eval("y > x"), 1.0);
  EXPECT_EQ(Eval("x > x"), 0.0);
  EXPECT_EQ(Eval("x >= x"), 1.0);
  EXPECT_EQ(Eval("x >= y"), 0.0);
  EXPECT_EQ(Eval("x == 2"), 1.0);
  EXPECT_EQ(Eval("x == y"), 0.0);
  EXPECT_EQ(Eval("x != y"), 1.0);
  EXPECT_EQ(Eval("x != 2"), 0.0);
  EXPECT_EQ(Eval("radar.locked == true"), 1.0);
}

TEST(ExpressionNominal, LogicOperatorsAndAliases) {
  EXPECT_EQ(Eval("true and false"), 0.0);
  EXPECT_EQ(Eval("true and true"), 1.0);
  EXPECT_EQ(Eval("false or true"), 1.0);
  EXPECT_EQ(Eval("false or false"), 0.0);
  EXPECT_EQ(Eval("not false"), 1.0);
  EXPECT_EQ(Eval("not x"), 0.0);
  EXPECT_EQ(Eval("true && false"), 0.0);
  EXPECT_EQ(Eval("false || true"), 1.0);
  EXPECT_EQ(Eval("!z"), 1.0);
  EXPECT_EQ(Eval("not not x"), 1.0);
  EXPECT_EQ(Eval("x and y"), 1.0);  // non-zero operands are true, result is 0/1
}

TEST(ExpressionNominal, LogicPrecedence) {
  EXPECT_EQ(Eval("false or true and false"), 0.0);  // false or (true and false)
  EXPECT_EQ(Eval("true or true and false"), 1.0);   // true or (...)
  EXPECT_EQ(Eval("not false and false"), 0.0);      // (not false) and false
  EXPECT_EQ(Eval("not x > y"), 1.0);                // not (2 > 3)
  EXPECT_EQ(Eval("1 + 2 < 4"), 1.0);                // (1+2) < 4
  EXPECT_EQ(Eval("(x < y) == true"), 1.0);
}

TEST(ExpressionNominal, VariablesWithDotsAndNames) {
  const Expression e = Expression::Parse("radar.locked and mach < 5 and x * mach > 8", Resolver());
  EXPECT_TRUE(e.EvaluateBool(Vars()));
  Variables v = Vars();
  v[3] = 0.0;
  EXPECT_FALSE(e.EvaluateBool(v));
  ASSERT_EQ(e.names().size(), 3u);
  EXPECT_EQ(e.names()[0], "radar.locked");
  EXPECT_EQ(e.names()[1], "mach");
  EXPECT_EQ(e.names()[2], "x");
  EXPECT_EQ(e.slots()[0], 3u);
  EXPECT_EQ(e.slots()[1], 4u);
  EXPECT_EQ(e.slots()[2], 0u);
  EXPECT_EQ(e.text(), "radar.locked and mach < 5 and x * mach > 8");
}

TEST(ExpressionNominal, ResolvedOnceThenReadsSlots) {
  int calls = 0;
  const VariableResolver counting = [&](std::string_view n) -> std::optional<std::size_t> {
    ++calls;
    return n == "a" ? std::optional<std::size_t>(0) : std::nullopt;
  };
  const Expression e = Expression::Parse("a + a * a", counting);
  EXPECT_EQ(calls, 3);
  Variables v = {3.0};
  EXPECT_DOUBLE_EQ(e.Evaluate(v), 12.0);
  v[0] = 1.0;
  EXPECT_DOUBLE_EQ(e.Evaluate(v), 2.0);
  EXPECT_EQ(calls, 3);
  EXPECT_EQ(e.names().size(), 1u);
}

TEST(ExpressionNominal, DivisionByZeroAndNanFollowIeee) {
  EXPECT_TRUE(std::isinf(Eval("1 / 0")));
  EXPECT_GT(Eval("1 / 0"), 0.0);
  EXPECT_LT(Eval("-1 / z"), 0.0);
  EXPECT_TRUE(std::isnan(Eval("0 / 0")));
  EXPECT_EQ(Eval("nan < 1"), 0.0);
  EXPECT_EQ(Eval("nan >= 1"), 0.0);
  EXPECT_EQ(Eval("nan == nan"), 0.0);
  EXPECT_EQ(Eval("nan != nan"), 1.0);
  EXPECT_FALSE(Expression::Parse("nan", Resolver()).EvaluateBool(Vars()));  // NaN is not true
  EXPECT_EQ(Eval("nan or false"), 0.0);
}

TEST(ExpressionOffNominal, UnknownNameReportsColumn) {
  const ParseError e = ErrorOf("x > 1 + machh");
  EXPECT_EQ(e.column(), 9u);
  EXPECT_STREQ(e.what(), "column 9: unknown name 'machh'");
  EXPECT_EQ(e.detail(), "unknown name 'machh'");
}

TEST(ExpressionOffNominal, MissingOperandAfterAnd) {
  const ParseError e = ErrorOf("x and");
  EXPECT_EQ(e.column(), 6u);  // end of text
  EXPECT_STREQ(e.what(), "column 6: expected an expression after 'and', found end of expression");
}

TEST(ExpressionOffNominal, SyntaxErrorsCarryColumns) {
  struct Case {
    const char* text;
    std::size_t column;
    const char* detail;
  };
  const Case cases[] = {
      {"", 1, "empty expression"},
      {"   ", 1, "empty expression"},
      {"x + * 2", 5, "expected an expression after '+', found '*'"},
      {"(x + 1", 7, "expected ')' to close '(' at column 1, found end of expression"},
      {"x = 1", 3, "unexpected '=' (did you mean '=='?)"},
      {"x & y", 3, "unexpected '&' (did you mean '&&'?)"},
      {"x | y", 3, "unexpected '|' (did you mean '||'?)"},
      {"1 < x < 2", 7, "comparisons do not chain; use 'and' (or parentheses)"},
      {"3abc", 1, "malformed number '3abc'"},
      {"1e+", 1, "malformed number '1e+'"},
      {"x.", 1, "malformed name 'x.'"},
      {"radar..locked", 1, "malformed name 'radar..locked'"},
      {"x # 2", 3, "unexpected character '#'"},
      {"x y", 3, "unexpected 'y' after expression"},
      {"x )", 3, "unexpected ')' after expression"},
      {"x + not y", 5, "'not' binds looser than arithmetic and comparisons; add parentheses"},
      {"1e999", 1, "number '1e999' is out of range"},
      {"and", 1, "expected an expression, found 'and'"},
  };
  for (const Case& c : cases) {
    const ParseError e = ErrorOf(c.text);
    EXPECT_EQ(e.column(), c.column) << c.text;
    EXPECT_EQ(e.detail(), c.detail) << c.text;
    EXPECT_EQ(std::string(e.what()), "column " + std::to_string(c.column) + ": " + c.detail) << c.text;
  }
}

TEST(ExpressionOffNominal, DeepNestingIsRejectedNotCrashed) {
  const std::string deep = std::string(200, '(') + "1" + std::string(200, ')');
  const ParseError e = ErrorOf(deep);
  EXPECT_EQ(e.detail(), "expression is nested too deeply");
  const std::string ok = std::string(20, '(') + "1" + std::string(20, ')');
  EXPECT_DOUBLE_EQ(Eval(ok), 1.0);
}

TEST(ExpressionOffNominal, KeywordsAreNotNames) {
  const VariableResolver any = [](std::string_view) -> std::optional<std::size_t> { return 0; };
  EXPECT_THROW(Expression::Parse("true + or", any), ParseError);
  EXPECT_NO_THROW(Expression::Parse("order + notice + android", any));
}

}  // namespace
}  // namespace edl::sm
