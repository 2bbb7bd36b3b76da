// nusselt/robust/sign.h — the result type of every predicate.
#pragma once

namespace nusselt::robust {

// The exact sign of a polynomial in the input doubles. The underlying integer value is -1, 0, +1,
// so signs multiply as integers: Sign(int(s) * int(t)).
enum class Sign : int { Negative = -1, Zero = 0, Positive = 1 };

constexpr Sign operator-(Sign s) { return static_cast<Sign>(-static_cast<int>(s)); }
constexpr Sign operator*(Sign s, Sign t) {
  return static_cast<Sign>(static_cast<int>(s) * static_cast<int>(t));
}
constexpr int ToInt(Sign s) { return static_cast<int>(s); }
constexpr const char* SignName(Sign s) {
  return s == Sign::Negative ? "negative" : (s == Sign::Zero ? "zero" : "positive");
}

}  // namespace nusselt::robust
