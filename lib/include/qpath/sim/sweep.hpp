#pragma once
// Many flights of one path: the Cartesian product of swept values (speed, turbulence seed, PCH,
// vehicle, turbulence intensity, gust, steady wind), flown in parallel. Each flight depends only
// on its own values: the same flight gives the same summary alone (pathsim with the same flags),
// in any sweep, in any order and on any number of threads. A shard is a contiguous block of the
// flights, so that shards 0..N-1 concatenated are the whole sweep in order.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "qpath/path/path.hpp"
#include "qpath/sim/simulator.hpp"
#include "qpath/sim/speed_preview.hpp"
#include "qpath/vehicle.hpp"

namespace qpath::sim {

//! What an axis of a sweep varies.
enum class SweepKind { speed, seed, pch, vehicle, turbulence, gust, wind };

//! One axis: its kind and its values, in order.
struct SweepAxis {
  SweepKind kind = SweepKind::speed;
  //! speed [m/s], seed, turbulence sigma [m/s], pch (1 on, 0 off); the value's index otherwise.
  std::vector<double> numbers;
  //! Every value as the table writes it: "12.5", "on", a vehicle file, a gust "t0:d:N,E,D".
  std::vector<std::string> texts;
  std::size_t size() const { return texts.size(); }
  //! The table's column for it: speed_mps, seed, pch, vehicle, turbulence_mps, gust, wind_mps.
  std::string column() const;
};

//! Parses "NAME=VALUES" (pathsim --sweep):
//! - speed=A:B:STEP or speed=V,V,... [m/s] (A, A+STEP, ... up to B within 1e-9 of STEP);
//! - seed=A:B (every integer) or seed=S,S,...: the turbulence generator's seed;
//! - pch=on,off;
//! - vehicle=FILE,FILE,... (loaded by the caller, in this order);
//! - turbulence=A:B:STEP or SIGMA,... [m/s] (the scale length as --turbulence, default 50 m);
//! - gust=SPEC;SPEC;... with SPEC "t0:duration:N,E,D" or "none" (replaces --gust);
//! - wind=N,E,D;N,E,D;... [m/s] (replaces --wind).
//! Throws InputError naming the axis and what was expected.
SweepAxis parse_sweep_axis(const std::string& text);

//! The product of axes; flight i's value on each axis, the last axis varying fastest (as nested
//! loops in the order given).
class Sweep {
 public:
  //! Throws InputError for an axis given twice, and for more than 2^40 flights.
  explicit Sweep(std::vector<SweepAxis> axes);
  std::size_t flights() const { return flights_; }
  const std::vector<SweepAxis>& axes() const { return axes_; }
  //! The axis of a kind, or null.
  const SweepAxis* axis(SweepKind kind) const;
  //! The index of flight's value on each axis.
  std::vector<std::size_t> values_of(std::size_t flight) const;

 private:
  std::vector<SweepAxis> axes_;
  std::size_t flights_ = 1;
};

//! Shard `index` of `count`: flights [begin, end) of the sweep, contiguous and in order.
struct Shard {
  std::size_t index = 0;
  std::size_t count = 1;
  std::size_t begin(std::size_t flights) const;
  std::size_t end(std::size_t flights) const;
};

//! Parses "I/N" with 0 <= I < N. Throws InputError.
Shard parse_shard(const std::string& text);

//! One flight of a sweep.
struct SweepFlight {
  std::size_t index = 0;    //!< in the whole sweep
  SimConfig config;         //!< the base config with the flight's values
  std::size_t vehicle = 0;  //!< index into the sweep's vehicles
};

//! Flight `index`: base with the axes' values applied. speed sets a constant speed; seed the
//! turbulence's seed (base must have turbulence, or the sweep a turbulence axis); turbulence its
//! sigma (base's scale length and seed, or the defaults); gust replaces base's gusts; wind the
//! steady wind. Throws InputError for a seed axis without turbulence.
SweepFlight sweep_flight(const Sweep& sweep, std::size_t index, const SimConfig& base);

//! The sweep of axes "NAME=VALUES" (parse_sweep_axis of each, in order). Throws InputError.
Sweep parse_sweep(const std::vector<std::string>& axes);

//! A setting given with a sweep, by the name its caller knows it by (a pathsim flag, a Python
//! keyword), and the kind of axis that replaces it.
struct GivenSetting {
  SweepKind replaced_by = SweepKind::speed;
  std::string name;
};

//! Throws InputError where an axis of the sweep replaces a setting given too: both at once would
//! leave one of them silently unused.
void refuse_replaced_settings(const Sweep& sweep, const std::vector<GivenSetting>& given);

//! The base configuration of a sweep's flights: with a turbulence axis and no turbulence in
//! base, the default turbulence seeded with seed (the axis sets its sigma); base otherwise. The
//! same flight alone is then the one with that turbulence and seed.
SimConfig sweep_base(const Sweep& sweep, SimConfig base, std::uint64_t seed);

//! The flight of simulate(), stopped early (nullopt) once *stop is set (checked every 1000 plant
//! steps); sink gets the log samples.
std::optional<SimSummary> fly_unless_stopped(const Path& path, const Vehicle& vehicle,
                                             const SimConfig& config, const std::atomic<bool>* stop,
                                             const SampleSink& sink = {});

//! How run_sweep flies.
//! Most threads a sweep flies on (pathsim --jobs; more is an InputError) [-].
inline constexpr unsigned kMaxSweepThreads = 4096;

struct SweepOptions {
  unsigned threads = 0;                     //!< 0: every core; at most kMaxSweepThreads
  const std::atomic<bool>* stop = nullptr;  //!< set: no new flights, running ones stop
  //! Flies one flight (default: fly_unless_stopped without a log), e.g. to log it; called from
  //! several threads at once.
  std::function<std::optional<SimSummary>(const SweepFlight&, const Vehicle&,
                                          const std::atomic<bool>*)>
      fly;
  //! Called after each finished flight with how many of the shard are done, one call at a time.
  std::function<void(std::size_t done, std::size_t total)> on_flight;
  //! Each flight previews (SimConfig::speed_limit) with its vehicle and its fastest commanded
  //! speed, as pathsim --preview alone: planned once per vehicle and speed, before the flights.
  std::optional<PreviewConfig> preview;
};

//! The flights of a shard and what each gave.
struct SweepResult {
  std::size_t begin = 0;  //!< the shard's first flight
  //! One per flight of the shard, in order; nullopt for a flight that was not flown (stopped).
  std::vector<std::optional<SimSummary>> summaries;
  bool complete() const;
  std::size_t flown() const;
};

//! Checks that vehicles holds one vehicle per value of the vehicle axis (or one, without it) and
//! every flight of the shard its config (sweep_flight, check_config); throws InputError.
void check_sweep(const Path& path, const std::vector<Vehicle>& vehicles, const Sweep& sweep,
                 const Shard& shard, const SimConfig& base);

//! Flies the shard's flights of the sweep on options.threads threads. vehicles holds one vehicle
//! per value of the vehicle axis (or one, without it). Checks the sweep first (check_sweep, and
//! options.threads), so that a bad value fails before any flight; plans the previews next.
SweepResult run_sweep(const Path& path, const std::vector<Vehicle>& vehicles, const Sweep& sweep,
                      const Shard& shard, const SimConfig& base, const SweepOptions& options);

}  // namespace qpath::sim
