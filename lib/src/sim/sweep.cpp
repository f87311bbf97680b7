#include "qpath/sim/sweep.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <initializer_list>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <utility>

#include <fmt/format.h>

#include "qpath/feasibility/feasibility.hpp"
#include "qpath/parallel_for.hpp"
#include "qpath/sim/wind_spec.hpp"
#include "qpath/source_location.hpp"

namespace qpath::sim {

namespace {

constexpr std::size_t kMaxFlights = std::size_t{1} << 40;
// The values of one axis are held (about 50 bytes each): a million at most, so that a typo such
// as speed=1:1000:1e-9 is refused at once instead of filling the memory. Products of axes of
// different kinds may reach kMaxFlights (they are never held).
constexpr std::size_t kMaxAxisValues = 1'000'000;

// The error for an axis of count values, more than an axis may have; expected: what would do.
InputError too_many_values(const std::string& what, const std::string& values, double count,
                           const char* expected) {
  return InputError(
      fmt::format("{}: '{}' has {:.0f} values, more than the {} an axis may have; "
                  "expected {}",
                  what, values, count, kMaxAxisValues, expected));
}

struct KindName {
  SweepKind kind;
  const char* name;
  const char* column;
};
constexpr KindName kKinds[] = {
    {SweepKind::speed, "speed", "speed_mps"},
    {SweepKind::seed, "seed", "seed"},
    {SweepKind::pch, "pch", "pch"},
    {SweepKind::vehicle, "vehicle", "vehicle"},
    {SweepKind::turbulence, "turbulence", "turbulence_mps"},
    {SweepKind::gust, "gust", "gust"},
    {SweepKind::wind, "wind", "wind_mps"},
};

std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t end = text.find(sep, start);
    parts.push_back(text.substr(start, end == std::string::npos ? end : end - start));
    if (end == std::string::npos) return parts;
    start = end + 1;
  }
}

// A number as the table writes it, and the value that text stands for (so that a flight flown
// alone with the text as its flag is the same flight).
void add_number(SweepAxis& axis, double value) {
  axis.texts.push_back(fmt::format("{:.12g}", value + 0.0));  // (-0 as 0)
  axis.numbers.push_back(std::stod(axis.texts.back()));
}

// A listed value given twice is refused (its flights would be flown twice, the same flights),
// compared by keys (one per value; the texts themselves where none are given): numbers and seeds
// by their value as the table writes it (5 and 5.0 are one), winds and gusts by their numbers
// (1,0,0 and 1.0,0,0), vehicle files by the file they name (h.yaml and ./h.yaml), pch as written.
void refuse_repeats(const SweepAxis& axis, const std::string& what, const std::string& values,
                    const std::vector<std::string>& keys = {}) {
  std::map<std::string, std::size_t> seen;
  for (std::size_t i = 0; i < axis.texts.size(); ++i) {
    const auto [first, inserted] = seen.emplace(keys.empty() ? axis.texts[i] : keys[i], i);
    if (inserted) continue;
    const std::string& before = axis.texts[first->second];
    throw InputError(fmt::format(
        "{}: '{}' has the value {} twice{}; expected each value once", what, values, before,
        before == axis.texts[i] ? "" : fmt::format(" ({} and {})", before, axis.texts[i])));
  }
}

// "A:B:STEP" (what: the axis, for messages) as its values, or "V,V,..." as written.
void add_numbers(SweepAxis& axis, const std::string& values, const std::string& what, double least,
                 double most) {
  if (values.find(':') != std::string::npos) {
    const std::vector<double> range = parse_number_list(values, ':', what);
    if (range.size() != 3 || !(range[2] > 0.0) || range[1] < range[0]) {
      throw InputError(
          fmt::format("{}: expected A:B:STEP with A <= B and STEP > 0, got '{}'", what, values));
    }
    const double count = std::floor((range[1] - range[0]) / range[2] + 1e-9) + 1.0;
    if (count > static_cast<double>(kMaxAxisValues)) {
      throw too_many_values(what, values, count, "a larger step or a shorter range");
    }
    for (double i = 0.0; i < count; i += 1.0) {
      add_number(axis, range[0] + i * range[2]);
      const std::size_t n = axis.numbers.size();
      if (n > 1 && axis.numbers[n - 1] == axis.numbers[n - 2]) {
        throw InputError(fmt::format(
            "{}: '{}' steps below the table's 12 digits ({} twice); expected a larger step", what,
            values, axis.texts.back()));
      }
    }
  } else {
    for (const double v : parse_number_list(values, ',', what)) add_number(axis, v);
    refuse_repeats(axis, what, values);
  }
  for (const double v : axis.numbers) {
    if (!(v >= least && v <= most)) {
      throw InputError(
          fmt::format("{}: expected values in [{:g}, {:g}], got {:g}", what, least, most, v));
    }
  }
}

void add_seeds(SweepAxis& axis, const std::string& values) {
  const auto parse = [&values](const std::string& part) {
    if (part.empty() || part.size() > 19 ||
        part.find_first_not_of("0123456789") != std::string::npos) {
      throw InputError(
          fmt::format("--sweep seed: expected A:B or S,S,... of whole numbers up to "
                      "19 digits, got '{}'",
                      values));
    }
    return std::stoull(part);
  };
  const std::vector<std::string> range = split(values, ':');
  if (range.size() == 2) {
    const unsigned long long a = parse(range[0]), b = parse(range[1]);
    if (b < a) {
      throw InputError(fmt::format("--sweep seed: expected A:B with A <= B, got '{}'", values));
    }
    if (b - a >= kMaxAxisValues) {
      throw too_many_values("--sweep seed", values, static_cast<double>(b - a) + 1.0,
                            "a shorter range");
    }
    for (unsigned long long s = a;; ++s) {
      axis.texts.push_back(std::to_string(s));
      axis.numbers.push_back(static_cast<double>(axis.numbers.size()));
      if (s == b) break;
    }
    return;
  }
  if (range.size() != 1) {
    throw InputError(fmt::format("--sweep seed: expected A:B or S,S,..., got '{}'", values));
  }
  for (const std::string& part : split(values, ',')) {
    axis.texts.push_back(std::to_string(parse(part)));
    axis.numbers.push_back(static_cast<double>(axis.numbers.size()));
  }
  refuse_repeats(axis, "--sweep seed", values);
}

// The texts of a list axis (pch, vehicle files, gusts, winds), each checked by key, which
// returns the value it stands for as a text to compare (refuse_repeats).
template <class Key>
void add_texts(SweepAxis& axis, const std::string& values, char sep, const std::string& what,
               const Key& key) {
  std::vector<std::string> keys;
  for (const std::string& part : split(values, sep)) {
    keys.push_back(key(part));
    axis.texts.push_back(part);
    axis.numbers.push_back(static_cast<double>(axis.numbers.size()));
  }
  refuse_repeats(axis, what, values, keys);
}

// Numbers as a key: each to its last bit, -0 as 0.
std::string numbers_key(std::initializer_list<double> numbers) {
  std::string key;
  for (const double v : numbers) key += fmt::format("{:a};", v + 0.0);
  return key;
}

}  // namespace

std::string SweepAxis::column() const {
  for (const KindName& k : kKinds) {
    if (k.kind == kind) return k.column;
  }
  return "";
}

SweepAxis parse_sweep_axis(const std::string& text) {
  const std::size_t equals = text.find('=');
  const std::string name = text.substr(0, equals);
  const KindName* kind = nullptr;
  for (const KindName& k : kKinds) {
    if (name == k.name) kind = &k;
  }
  if (equals == std::string::npos || !kind || equals + 1 == text.size()) {
    throw InputError(fmt::format(
        "--sweep: expected NAME=VALUES with NAME one of speed, seed, pch, vehicle, turbulence, "
        "gust, wind (e.g. speed=4:12:0.5, seed=1:50, pch=on,off), got '{}'",
        text));
  }
  const std::string values = text.substr(equals + 1);
  const std::string what = "--sweep " + name;
  SweepAxis axis;
  axis.kind = kind->kind;
  switch (axis.kind) {
    case SweepKind::speed:
      add_numbers(axis, values, what, 0.0, kMaxSpeedMps);
      break;
    case SweepKind::turbulence:
      add_numbers(axis, values, what, 0.0, kMaxTurbulenceSigmaMps);
      break;
    case SweepKind::seed:
      add_seeds(axis, values);
      break;
    case SweepKind::pch:
      add_texts(axis, values, ',', what, [&](const std::string& v) {
        if (v != "on" && v != "off") {
          throw InputError(fmt::format("{}: expected on and/or off, got '{}'", what, v));
        }
        return v;
      });
      for (std::size_t i = 0; i < axis.size(); ++i) axis.numbers[i] = axis.texts[i] == "on";
      break;
    case SweepKind::vehicle:
      add_texts(axis, values, ',', what, [&](const std::string& v) {
        if (v.empty())
          throw InputError(fmt::format("{}: an empty file name in '{}'", what, values));
        std::error_code error;  // (a file that is not there is found missing when it is read)
        const std::filesystem::path file = std::filesystem::weakly_canonical(v, error);
        return error ? v : file.string();
      });
      break;
    case SweepKind::gust:
      add_texts(axis, values, ';', what, [&](const std::string& v) {
        if (v == "none") return v;
        const Gust g = parse_gust(v, what);
        const Eigen::Vector3d& a = g.amplitude_N_mps;
        return numbers_key({g.start_s, g.duration_s, a.x(), a.y(), a.z()});
      });
      break;
    case SweepKind::wind:
      add_texts(axis, values, ';', what, [&](const std::string& v) {
        const Eigen::Vector3d w = parse_wind_vector(v, what);
        return numbers_key({w.x(), w.y(), w.z()});
      });
      break;
  }
  return axis;
}

Sweep::Sweep(std::vector<SweepAxis> axes) : axes_(std::move(axes)) {
  for (std::size_t i = 0; i < axes_.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (axes_[i].kind == axes_[j].kind) {
        throw InputError(
            fmt::format("--sweep: {} is swept twice; give its values once", axes_[i].column()));
      }
    }
    if (axes_[i].size() == 0) throw InputError("--sweep: an axis without values");
    if (flights_ > kMaxFlights / axes_[i].size()) {
      throw InputError("--sweep: more than 2^40 flights; expected fewer values");
    }
    flights_ *= axes_[i].size();
  }
}

const SweepAxis* Sweep::axis(SweepKind kind) const {
  for (const SweepAxis& a : axes_) {
    if (a.kind == kind) return &a;
  }
  return nullptr;
}

std::vector<std::size_t> Sweep::values_of(std::size_t flight) const {
  std::vector<std::size_t> values(axes_.size());
  for (std::size_t i = axes_.size(); i-- > 0;) {
    values[i] = flight % axes_[i].size();
    flight /= axes_[i].size();
  }
  return values;
}

std::size_t Shard::begin(std::size_t flights) const {
  // (128-bit products: index * flights fits, as flights <= 2^40 and count < 2^24.)
  return static_cast<std::size_t>(static_cast<unsigned __int128>(flights) * index / count);
}

std::size_t Shard::end(std::size_t flights) const {
  return static_cast<std::size_t>(static_cast<unsigned __int128>(flights) * (index + 1) / count);
}

Shard parse_shard(const std::string& text) {
  const std::vector<std::string> parts = split(text, '/');
  const auto whole = [](const std::string& s) {
    return !s.empty() && s.size() <= 7 && s.find_first_not_of("0123456789") == std::string::npos;
  };
  if (parts.size() != 2 || !whole(parts[0]) || !whole(parts[1]) ||
      std::stoul(parts[0]) >= std::stoul(parts[1])) {
    throw InputError(fmt::format(
        "--shard: expected I/N with 0 <= I < N <= 9999999 (e.g. 0/4 for the first of four), got "
        "'{}'",
        text));
  }
  return {std::stoul(parts[0]), std::stoul(parts[1])};
}

SweepFlight sweep_flight(const Sweep& sweep, std::size_t index, const SimConfig& base) {
  SweepFlight flight{index, base, 0};
  SimConfig& c = flight.config;
  const std::vector<std::size_t> values = sweep.values_of(index);
  const std::vector<SweepAxis>& axes = sweep.axes();
  // The turbulence first: a seed axis applies to it.
  for (std::size_t i = 0; i < axes.size(); ++i) {
    if (axes[i].kind != SweepKind::turbulence) continue;
    Turbulence t = c.wind.turbulence.value_or(Turbulence{});
    if (t.model != TurbulenceModel::gauss_markov) {
      throw InputError(
          "--sweep turbulence: sweeps the Gauss-Markov model's sigma, not Dryden turbulence "
          "(whose intensity comes from its severity and altitude); sweep its seed instead");
    }
    t.sigma_mps = axes[i].numbers[values[i]];
    c.wind.turbulence = t;
  }
  for (std::size_t i = 0; i < axes.size(); ++i) {
    const SweepAxis& axis = axes[i];
    const std::size_t v = values[i];
    switch (axis.kind) {
      case SweepKind::speed:
        c.speed = ConstantSpeed{axis.numbers[v]};
        break;
      case SweepKind::seed:
        if (!c.wind.turbulence) {
          throw InputError(
              "--sweep seed: the seed is the turbulence's; expected --turbulence SIGMA[:L] or a "
              "turbulence axis");
        }
        c.wind.turbulence->seed = std::stoull(axis.texts[v]);
        break;
      case SweepKind::pch:
        c.pch = axis.numbers[v] != 0.0;
        break;
      case SweepKind::vehicle:
        flight.vehicle = v;
        break;
      case SweepKind::turbulence:
        break;
      case SweepKind::gust:
        c.wind.gusts.clear();
        if (axis.texts[v] != "none") c.wind.gusts.push_back(parse_gust(axis.texts[v]));
        break;
      case SweepKind::wind:
        c.wind.constant_N_mps = parse_wind_vector(axis.texts[v], "--sweep wind");
        break;
    }
  }
  return flight;
}

Sweep parse_sweep(const std::vector<std::string>& axes) {
  std::vector<SweepAxis> parsed;
  parsed.reserve(axes.size());
  for (const std::string& a : axes) parsed.push_back(parse_sweep_axis(a));
  return Sweep(std::move(parsed));
}

void refuse_replaced_settings(const Sweep& sweep, const std::vector<GivenSetting>& given) {
  for (const GivenSetting& g : given) {
    if (!sweep.axis(g.replaced_by)) continue;
    for (const KindName& k : kKinds) {
      if (k.kind != g.replaced_by) continue;
      throw InputError(
          fmt::format("--sweep {}=... replaces {}; expected one of them", k.name, g.name));
    }
  }
}

SimConfig sweep_base(const Sweep& sweep, SimConfig base, std::uint64_t seed) {
  if (!base.wind.turbulence && sweep.axis(SweepKind::turbulence)) {
    base.wind.turbulence.emplace().seed = seed;
  }
  return base;
}

std::optional<SimSummary> fly_unless_stopped(const Path& path, const Vehicle& vehicle,
                                             const SimConfig& config, const std::atomic<bool>* stop,
                                             const SampleSink& sink) {
  Simulator simulator(path, vehicle, config);
  for (std::size_t steps = 0; simulator.step(); ++steps) {
    if (sink && simulator.on_log_step()) sink(simulator.sample());
    if (stop && steps % 1000 == 0 && stop->load()) return std::nullopt;
  }
  return simulator.summary();
}

bool SweepResult::complete() const {
  return std::all_of(summaries.begin(), summaries.end(),
                     [](const auto& s) { return s.has_value(); });
}

std::size_t SweepResult::flown() const {
  return static_cast<std::size_t>(std::count_if(summaries.begin(), summaries.end(),
                                                [](const auto& s) { return s.has_value(); }));
}

namespace {

// A flight's preview depends on its vehicle and its fastest commanded speed only.
using PreviewKey = std::pair<std::size_t, double>;
using PreviewPlans = std::map<PreviewKey, std::shared_ptr<const SpeedProfile>>;

PreviewKey preview_key(const SweepFlight& flight) {
  return {flight.vehicle, fastest_commanded_speed(flight.config.speed)};
}

// The previews of flights [begin, begin + count), each planned once, in parallel.
PreviewPlans plan_previews(const Path& path, const std::vector<Vehicle>& vehicles,
                           const Sweep& sweep, std::size_t begin, std::size_t count,
                           const SimConfig& base, const PreviewConfig& preview, unsigned threads) {
  PreviewPlans plans;
  for (std::size_t i = 0; i < count; ++i) plans[preview_key(sweep_flight(sweep, begin + i, base))];
  std::vector<std::pair<const PreviewKey, std::shared_ptr<const SpeedProfile>>*> todo;
  for (auto& entry : plans) todo.push_back(&entry);
  parallel_for(todo.size(), threads, [&](std::size_t i) {
    const auto& [vehicle, speed] = todo[i]->first;
    todo[i]->second = std::make_shared<const SpeedProfile>(
        preview_speed_limit(path, vehicles[vehicle], preview, speed));
  });
  return plans;
}

}  // namespace

void check_sweep(const Path& path, const std::vector<Vehicle>& vehicles, const Sweep& sweep,
                 const Shard& shard, const SimConfig& base) {
  const std::size_t needed =
      sweep.axis(SweepKind::vehicle) ? sweep.axis(SweepKind::vehicle)->size() : 1;
  if (vehicles.size() != needed) {
    throw InputError(fmt::format("a sweep over {} vehicle{} was given {}", needed,
                                 needed == 1 ? "" : "s", vehicles.size()));
  }
  for (std::size_t i = shard.begin(sweep.flights()); i < shard.end(sweep.flights()); ++i) {
    const SweepFlight flight = sweep_flight(sweep, i, base);
    check_config(flight.config, vehicles[flight.vehicle], path);
  }
}

SweepResult run_sweep(const Path& path, const std::vector<Vehicle>& vehicles, const Sweep& sweep,
                      const Shard& shard, const SimConfig& base, const SweepOptions& options) {
  if (options.threads > kMaxSweepThreads) {
    throw InputError(fmt::format("a sweep flies on at most {} threads, got {}", kMaxSweepThreads,
                                 options.threads));
  }
  check_sweep(path, vehicles, sweep, shard, base);
  SweepResult result;
  result.begin = shard.begin(sweep.flights());
  const std::size_t count = shard.end(sweep.flights()) - result.begin;
  result.summaries.resize(count);
  const PreviewPlans previews = options.preview
                                    ? plan_previews(path, vehicles, sweep, result.begin, count,
                                                    base, *options.preview, options.threads)
                                    : PreviewPlans{};
  std::mutex done_mutex;
  std::size_t done = 0;
  parallel_for(count, options.threads, [&](std::size_t i) {
    if (options.stop && options.stop->load()) return;
    SweepFlight flight = sweep_flight(sweep, result.begin + i, base);
    if (options.preview) flight.config.speed_limit = previews.at(preview_key(flight));
    const Vehicle& vehicle = vehicles[flight.vehicle];
    result.summaries[i] = options.fly
                              ? options.fly(flight, vehicle, options.stop)
                              : fly_unless_stopped(path, vehicle, flight.config, options.stop);
    if (!result.summaries[i] || !options.on_flight) return;
    const std::lock_guard lock(done_mutex);
    options.on_flight(++done, count);
  });
  return result;
}

}  // namespace qpath::sim
