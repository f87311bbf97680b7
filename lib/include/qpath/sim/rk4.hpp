#pragma once
// The classical fourth-order Runge-Kutta step, written once for any state type.

namespace qpath::sim {

//! One RK4 step of x' = f(t, x) from t over h, where the caller has k1 = f(t, x) already. f(t, x)
//! gives a derivative, which has + and a product with a double; add(x, d, h, last) is x + h d,
//! with last = true for the final combination only (where a state may renormalize, e.g. a
//! quaternion).
template <class State, class Derivative, class F, class Add>
State rk4_step(const State& x, const Derivative& k1, double t, double h, const F& f,
               const Add& add) {
  const auto k2 = f(t + 0.5 * h, add(x, k1, 0.5 * h, false));
  const auto k3 = f(t + 0.5 * h, add(x, k2, 0.5 * h, false));
  const auto k4 = f(t + h, add(x, k3, h, false));
  return add(x, k1 + 2.0 * (k2 + k3) + k4, h / 6.0, true);
}

//! One RK4 step of x' = f(t, x) from t over h (the same with k1 = f(t, x)).
template <class State, class F, class Add>
State rk4_step(const State& x, double t, double h, const F& f, const Add& add) {
  return rk4_step(x, f(t, x), t, h, f, add);
}

}  // namespace qpath::sim
