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

// Functions: values against <cmath> identities and known values.
TEST(ExpressionFunctions, KnownValues) {
  const double pi = std::acos(-1.0);
  EXPECT_DOUBLE_EQ(Eval("sqrt(16)"), 4.0);
  EXPECT_DOUBLE_EQ(Eval("abs(-x)"), 2.0);
  EXPECT_DOUBLE_EQ(Eval("deg2rad(180)"), pi);
  EXPECT_DOUBLE_EQ(Eval("rad2deg(atan2(1, 1))"), 45.0);
  EXPECT_DOUBLE_EQ(Eval("hypot(3, 4)"), 5.0);
  EXPECT_DOUBLE_EQ(Eval("pow(x, y)"), 8.0);
  EXPECT_DOUBLE_EQ(Eval("min(x, y) + max(x, y)"), 5.0);
  EXPECT_DOUBLE_EQ(Eval("log(exp(1.5))"), 1.5);
  EXPECT_DOUBLE_EQ(Eval("log10(1000)"), 3.0);
  EXPECT_DOUBLE_EQ(Eval("floor(-2.5)"), -3.0);
  EXPECT_NEAR(Eval("sin(deg2rad(30))"), 0.5, 1e-15);
  EXPECT_NEAR(Eval("cos(deg2rad(60))"), 0.5, 1e-15);
  EXPECT_NEAR(Eval("tan(deg2rad(45))"), 1.0, 1e-15);
  EXPECT_NEAR(Eval("rad2deg(asin(0.5)) + rad2deg(acos(0.5)) + rad2deg(atan(1))"), 30.0 + 60.0 + 45.0, 1e-12);
  // Nested calls, arguments that are whole expressions, precedence around a call.
  EXPECT_DOUBLE_EQ(Eval("2 * max(x + 1, min(y, 10)) - 1"), 5.0);
  EXPECT_DOUBLE_EQ(Eval("-sqrt(4) * 3"), -6.0);
  EXPECT_EQ(Eval("max(x, y) > 2 and not min(z, 1)"), 1.0);
}

// A great-circle distance written in the grammar (haversine) against the
// known quarter meridian: from the equator to the pole on a unit sphere.
TEST(ExpressionFunctions, HaversineDistance) {
  const std::map<std::string, std::size_t, std::less<>> slots = {{"lat1", 0}, {"lon1", 1}, {"lat2", 2}, {"lon2", 3}};
  const VariableResolver r = [&](std::string_view n) -> std::optional<std::size_t> {
    const auto it = slots.find(n);
    if (it == slots.end()) return std::nullopt;
    return it->second;
  };
  const Expression e = Expression::Parse(
      "2 * asin(sqrt(pow(sin(deg2rad(lat2 - lat1) / 2), 2) + cos(deg2rad(lat1)) * cos(deg2rad(lat2)) * "
      "pow(sin(deg2rad(lon2 - lon1) / 2), 2)))",
      r);
  EXPECT_NEAR(e.Evaluate({0.0, 10.0, 90.0, 10.0}), std::acos(-1.0) / 2, 1e-15);
  EXPECT_NEAR(e.Evaluate({0.0, 0.0, 0.0, 90.0}), std::acos(-1.0) / 2, 1e-15);
}

TEST(ExpressionFunctions, NanAndDomainFollowCmath) {
  EXPECT_TRUE(std::isnan(Eval("sqrt(-1)")));
  EXPECT_TRUE(std::isnan(Eval("log(-1)")));
  EXPECT_TRUE(std::isnan(Eval("min(nan, 1)")));
  EXPECT_TRUE(std::isnan(Eval("max(1, nan)")));
  EXPECT_TRUE(std::isinf(Eval("log(0)")));
}

TEST(ExpressionFunctions, ErrorsNameTheFunction) {
  EXPECT_EQ(std::string(ErrorOf("1 + sqr(2)").what()), "column 5: unknown function 'sqr'");
  EXPECT_EQ(std::string(ErrorOf("sqrt(1, 2)").what()), "column 1: 'sqrt' takes 1 argument, got 2");
  EXPECT_EQ(std::string(ErrorOf("atan2(1)").what()), "column 1: 'atan2' takes 2 arguments, got 1");
  EXPECT_EQ(std::string(ErrorOf("max()").what()), "column 1: 'max' takes 2 arguments, got 0");
  EXPECT_EQ(std::string(ErrorOf("min(1 2)").what()),
            "column 7: expected ',' or ')' in the arguments of 'min', found '2'");
  EXPECT_EQ(std::string(ErrorOf("abs(1").what()),
            "column 6: expected ',' or ')' in the arguments of 'abs', found end of expression");
  EXPECT_EQ(ErrorOf("1, 2").column(), 2u);  // a comma outside a call
  EXPECT_EQ(ErrorOf("sqrt(,)").column(), 6u);
}

TEST(ExpressionFunctions, DeepNestedCallsAreRejectedNotCrashed) {
  std::string text;
  for (int i = 0; i < 200; ++i) text += "abs(";
  text += "1";
  for (int i = 0; i < 200; ++i) text += ")";
  EXPECT_THROW(Expression::Parse(text, Resolver()), ParseError);
}

}  // namespace
}  // namespace edl::sm
