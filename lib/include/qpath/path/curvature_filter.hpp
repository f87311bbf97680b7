#pragma once
// The critically damped curvature filter of eq 11, k'' + 2 w k' + w^2 k = w^2 k_d, solved exactly.
// Curvature is handled as one complex number k = k1 + i k2: the filter is real and linear, so it
// acts on both components at once.

#include <complex>

namespace qpath {

using Complex = std::complex<double>;

//! Desired curvature on one segment as a function of the segment-local arclength s [m]:
//! k_d(s) = offset + slope * s + phasor * exp(i * rate * s). Straights and turns use offset,
//! clothoid ramps add slope, helices use the rotating phasor.
struct DesiredCurvature {
  Complex offset{0.0, 0.0};  //!< [1/m]
  Complex slope{0.0, 0.0};   //!< [1/m^2]
  Complex phasor{0.0, 0.0};  //!< [1/m]
  double rate_1pm = 0.0;     //!< rotation rate of the phasor [rad/m]

  //! k_d(s) [1/m]
  Complex at(double s_m) const;
};

//! Filter state: curvature and its derivative with respect to arclength.
struct CurvatureState {
  Complex k{0.0, 0.0};   //!< [1/m]
  Complex dk{0.0, 0.0};  //!< [1/m^2]
};

//! Steady-state gain of the filter for an input rotating at rate [rad/m]: w^2 / (w + i rate)^2.
Complex filter_gain(double omega_n_1pm, double rate_1pm);

//! The filter's settled (particular) response to kd at segment-local s: what the state converges
//! to once the transient from earlier inputs has died out.
CurvatureState steady_response(const DesiredCurvature& kd, double omega_n_1pm, double s_m);

//! steady_response for one input, quick to evaluate along its segment (the gain is computed once).
class SteadyResponse {
 public:
  SteadyResponse(const DesiredCurvature& kd, double omega_n_1pm);
  //! The settled state at segment-local s.
  CurvatureState at(double s_m) const;

 private:
  DesiredCurvature kd_;
  double two_over_omega_;
  Complex gain_phasor_;  // filter_gain(omega, rate) * phasor
};

//! k'' from eq 11 for a state and the desired curvature at the same place [1/m^3].
Complex curvature_second_derivative(const CurvatureState& x, Complex k_desired, double omega_n_1pm);

//! An exact step of the filter over a fixed arclength ds, precomputed for repeated use.
class FilterStep {
 public:
  FilterStep(double omega_n_1pm, double ds_m);
  //! The state at segment-local s0 + ds, given the state at s0 (exact for the input kd).
  CurvatureState advance(const CurvatureState& x, const DesiredCurvature& kd, double s0_m) const;
  //! The same, given the input's settled states p0 at s0 and p1 at s0 + ds.
  CurvatureState advance(const CurvatureState& x, const CurvatureState& p0,
                         const CurvatureState& p1) const;
  double ds_m() const { return ds_; }
  double omega_n_1pm() const { return omega_; }

 private:
  double omega_, ds_;
  double phi_[2][2];  // state transition of the homogeneous solution over ds
};

// The functions evaluated at every sample, inline: out of line, their complex arguments and
// results went through the stack (store-forwarding stalls).

inline Complex DesiredCurvature::at(double s_m) const {
  Complex k = offset + slope * s_m;
  if (phasor != Complex(0.0, 0.0)) k += phasor * std::polar(1.0, rate_1pm * s_m);
  return k;
}

inline CurvatureState SteadyResponse::at(double s) const {
  CurvatureState p{kd_.offset + kd_.slope * (s - two_over_omega_), kd_.slope};
  if (gain_phasor_ != Complex(0.0, 0.0)) {
    const Complex rotating = gain_phasor_ * std::polar(1.0, kd_.rate_1pm * s);
    p.k += rotating;
    p.dk += Complex(0.0, kd_.rate_1pm) * rotating;
  }
  return p;
}

inline Complex curvature_second_derivative(const CurvatureState& x, Complex k_desired,
                                           double omega_n_1pm) {
  return omega_n_1pm * omega_n_1pm * (k_desired - x.k) - 2.0 * omega_n_1pm * x.dk;
}

inline CurvatureState FilterStep::advance(const CurvatureState& x, const CurvatureState& p0,
                                          const CurvatureState& p1) const {
  const Complex e = x.k - p0.k;
  const Complex de = x.dk - p0.dk;
  return {p1.k + phi_[0][0] * e + phi_[0][1] * de, p1.dk + phi_[1][0] * e + phi_[1][1] * de};
}

}  // namespace qpath
