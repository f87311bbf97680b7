#pragma once
// The flight envelope of a sweep: for each vehicle, PCH on/off and commanded speed, the spread of
// the maximum cross-track error over the other swept values (turbulence seeds, gusts, winds):
// median, 95th percentile and maximum, with the path's design velocity v_max (pathcheck --vmax)
// beside it. The picture of the paper's argument: up to v_max the path is flown closely, beyond
// it PCH keeps the vehicle on the path and without PCH it leaves it.

#include <cstddef>
#include <string>
#include <vector>

namespace qpath::sim {

//! What the envelope takes of one flight.
struct EnvelopeFlight {
  std::string vehicle;  //!< the vehicle's name or file ("" for the one vehicle of a sweep)
  bool pch = true;
  double speed_mps = 0.0;          //!< commanded constant speed [m/s]
  double max_cross_track_m = 0.0;  //!< the flight's maximum (infinite if it diverged) [m]
  bool reached_end = false;
  double vmax_mps = 0.0;  //!< the vehicle's design velocity on the path (NaN: unknown) [m/s]
};

//! One point of the envelope: the flights of one vehicle, PCH setting and speed.
struct EnvelopePoint {
  std::string vehicle;
  bool pch = true;
  double speed_mps = 0.0;             //!< [m/s]
  std::size_t flights = 0;            //!< how many flights it pools
  std::size_t reached = 0;            //!< of which reached the end
  double median_cross_track_m = 0.0;  //!< [m]
  double p95_cross_track_m = 0.0;     //!< 95th percentile [m]
  double max_cross_track_m = 0.0;     //!< [m]
  double vmax_mps = 0.0;              //!< as in the flights [m/s]
};

//! The q-quantile (q in [0, 1]) of values by linear interpolation between order statistics
//! (numpy's default, "type 7"); NaN for no values. A NaN value counts as +infinity.
double quantile(std::vector<double> values, double q);

//! The envelope: one point per (vehicle, pch, speed), sorted by vehicle (in order of first
//! appearance), PCH on before off, then speed.
std::vector<EnvelopePoint> flight_envelope(const std::vector<EnvelopeFlight>& flights);

}  // namespace qpath::sim
