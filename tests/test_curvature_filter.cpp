// The curvature filter (eq 11) against its analytic solutions.
#include <catch2/catch.hpp>

#include "qpath/path/curvature_filter.hpp"

using namespace qpath;

namespace {
// Walks the filter from s = 0 to s_end in steps of ds.
CurvatureState run(const DesiredCurvature& kd, double omega, double ds, double s_end,
                   CurvatureState x = {}) {
  const FilterStep step(omega, ds);
  for (double s = 0.0; s < s_end - 1e-12; s += ds) x = step.advance(x, kd, s);
  return x;
}
}  // namespace

TEST_CASE("FilterStep: a step in desired curvature gives the critically damped step response") {
  const double omega = 1.3, K = 0.2;
  const DesiredCurvature kd{Complex(K, -0.5 * K)};
  for (double s_end : {0.1, 0.77, 2.0, 5.0}) {
    // k(s) = K (1 - e^{-w s}(1 + w s)), k'(s) = K w^2 s e^{-w s}
    const CurvatureState x = run(kd, omega, 0.01, s_end);
    const double g = 1.0 - std::exp(-omega * s_end) * (1.0 + omega * s_end);
    const double dg = omega * omega * s_end * std::exp(-omega * s_end);
    CHECK(std::abs(x.k - kd.offset * g) < 1e-14);
    CHECK(std::abs(x.dk - kd.offset * dg) < 1e-14);
  }
}

TEST_CASE("FilterStep: exact for any step size, so coarse and fine steps agree") {
  const double omega = 2.0;
  const DesiredCurvature ramp{Complex(0.01, 0.02), Complex(0.03, -0.01)};
  const CurvatureState coarse = run(ramp, omega, 0.5, 3.0);
  const CurvatureState fine = run(ramp, omega, 0.001, 3.0);
  CHECK(std::abs(coarse.k - fine.k) < 1e-12);
  CHECK(std::abs(coarse.dk - fine.dk) < 1e-12);
}

TEST_CASE("FilterStep: the state satisfies eq 11 (finite-difference check of k'')") {
  const double omega = 1.7, h = 1e-4;
  const DesiredCurvature kd{Complex(0.05, 0.0), Complex(0.01, 0.02), Complex(0.03, 0.01), 0.4};
  const CurvatureState x = run(kd, omega, 0.01, 1.5);
  const FilterStep small(omega, h);
  const CurvatureState next = small.advance(x, kd, 1.5);
  const Complex second = curvature_second_derivative(x, kd.at(1.5), omega);
  CHECK(std::abs((next.k - x.k) / h - x.dk) < 1e-4 * std::abs(x.dk) + 1e-8);
  CHECK(std::abs((next.dk - x.dk) / h - second) < 1e-3 * std::abs(second) + 1e-8);
}

TEST_CASE("FilterStep: unit DC gain and preserved area, so a turn turns by its angle") {
  // Integral of k equals integral of k_d once the transient has died out.
  const double omega = 1.0, K = 0.1, hold = 15.0, ds = 0.01;
  const FilterStep step(omega, ds);
  CurvatureState x;
  double area = 0.0;
  for (int i = 0; i < 6000; ++i) {
    const double s = i * ds;
    const DesiredCurvature kd{Complex(s < hold ? K : 0.0, 0.0)};
    const CurvatureState next = step.advance(x, kd, s);
    area += 0.5 * ds * (x.k.real() + next.k.real());  // trapezoid, error O(ds^2 k'')
    x = next;
  }
  CHECK(area == Approx(K * hold).epsilon(1e-5));
}

TEST_CASE("steady_response: a rotating input is followed with the gain w^2 / (w + i r)^2") {
  const double omega = 1.2, rate = 0.3;
  const DesiredCurvature kd{0.0, 0.0, Complex(0.04, 0.0), rate};
  const CurvatureState settled = run(kd, omega, 0.01, 40.0);
  const Complex expected = filter_gain(omega, rate) * kd.phasor * std::polar(1.0, rate * 40.0);
  CHECK(std::abs(settled.k - expected) < 1e-12);
  CHECK(std::abs(steady_response(kd, omega, 40.0).k - expected) < 1e-15);
  CHECK(std::abs(filter_gain(omega, 0.0) - 1.0) < 1e-15);
}
