#include "qpath/path/curvature_filter.hpp"

#include <cmath>

namespace qpath {

// A particular solution of eq 11 for the input kd, and its derivative, at local arclength s.
// For offset + slope s: k_p = offset + slope (s - 2/w). For a rotating phasor: gain * phasor e^{i r
// s}.
CurvatureState steady_response(const DesiredCurvature& kd, double omega, double s) {
  CurvatureState p;
  p.k = kd.offset + kd.slope * (s - 2.0 / omega);
  p.dk = kd.slope;
  if (kd.phasor != Complex(0.0, 0.0)) {
    const Complex rotating =
        filter_gain(omega, kd.rate_1pm) * kd.phasor * std::polar(1.0, kd.rate_1pm * s);
    p.k += rotating;
    p.dk += Complex(0.0, kd.rate_1pm) * rotating;
  }
  return p;
}

SteadyResponse::SteadyResponse(const DesiredCurvature& kd, double omega)
    : kd_(kd),
      two_over_omega_(2.0 / omega),
      gain_phasor_(kd.phasor == Complex(0.0, 0.0) ? Complex(0.0, 0.0)
                                                  : filter_gain(omega, kd.rate_1pm) * kd.phasor) {}

Complex filter_gain(double omega_n_1pm, double rate_1pm) {
  const Complex denominator = Complex(omega_n_1pm, rate_1pm);
  return omega_n_1pm * omega_n_1pm / (denominator * denominator);
}

FilterStep::FilterStep(double omega_n_1pm, double ds_m) : omega_(omega_n_1pm), ds_(ds_m) {
  // Homogeneous solution e(s) = (A + B s) exp(-w s): transition matrix over ds.
  const double decay = std::exp(-omega_ * ds_);
  phi_[0][0] = decay * (1.0 + omega_ * ds_);
  phi_[0][1] = decay * ds_;
  phi_[1][0] = -decay * omega_ * omega_ * ds_;
  phi_[1][1] = decay * (1.0 - omega_ * ds_);
}

CurvatureState FilterStep::advance(const CurvatureState& x, const DesiredCurvature& kd,
                                   double s0_m) const {
  return advance(x, steady_response(kd, omega_, s0_m), steady_response(kd, omega_, s0_m + ds_));
}

}  // namespace qpath
