// The Python module `qpath` (pybind11): compile a script, load a vehicle, check, derive the
// design velocity, fit, and fly, with samples and logs as numpy arrays keyed by the CSV's
// column names. Input errors raise qpath.InputError (a ValueError) with the file:line:column
// message. Bindings only: every computation is the library's.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <tuple>
#include <variant>
#include <vector>

#include <fmt/format.h>

#include "qpath/feasibility/curvature_fit.hpp"
#include "qpath/feasibility/design_velocity.hpp"
#include "qpath/feasibility/feasibility.hpp"
#include "qpath/feasibility/path_design.hpp"
#include "qpath/feasibility/speed_profile.hpp"
#include "qpath/flight/trajectory.hpp"
#include "qpath/io/csv/path_csv.hpp"
#include "qpath/io/csv/sim_log_csv.hpp"
#include "qpath/io/csv/sweep_csv.hpp"
#include "qpath/io/csv/trajectory_csv.hpp"
#include "qpath/io/path_input.hpp"
#include "qpath/io/yaml/script_yaml.hpp"
#include "qpath/io/yaml/vehicle_yaml.hpp"
#include "qpath/path/path_generator.hpp"
#include "qpath/path/path_solver.hpp"
#include "qpath/sim/simulator.hpp"
#include "qpath/sim/speed_preview.hpp"
#include "qpath/sim/sweep.hpp"
#include "qpath/sim/wind_spec.hpp"
#include "qpath/version.hpp"
#include "without_gil.hpp"

namespace py = pybind11;
using namespace qpath;
using qpath::python::run_interruptibly;
using qpath::python::without_gil;

namespace {

// A script from a file name (an existing file) or from YAML text.
// Whether text_or_file names a file rather than holding the YAML text: one line that is a file,
// or one without the ':' every script's text has (a missing file is then said to be missing).
bool names_file(const std::string& text_or_file) {
  std::error_code error;
  return text_or_file.find('\n') == std::string::npos &&
         (std::filesystem::is_regular_file(text_or_file, error) ||
          text_or_file.find(':') == std::string::npos);
}

// The script of a file (named after it when it has no name) or of YAML text.
Script script_from(const std::string& text_or_file) {
  if (!names_file(text_or_file)) return parse_script(text_or_file, "<string>");
  PathInput input = read_path_input(text_or_file);
  if (!input.script) {
    throw InputError(fmt::format("{}: a path CSV; expected a script", text_or_file));
  }
  return std::move(*input.script);
}

// A read-only numpy array of values.
py::array_t<double> read_only_array(const std::vector<double>& values) {
  py::array_t<double> out(static_cast<py::ssize_t>(values.size()), values.data());
  out.attr("setflags")(false);
  return out;
}

// A speed profile of arrays from Python, checked as a profile file is (increasing finite l,
// finite speeds in [0, kMaxSpeedMps]).
SpeedProfile profile_of(const std::vector<double>& l_m, const std::vector<double>& speed_mps) {
  if (l_m.empty() || l_m.size() != speed_mps.size()) {
    throw InputError("SpeedProfile: expected l_m and speed_mps of the same length, at least 1");
  }
  for (std::size_t i = 0; i < l_m.size(); ++i) {
    if (!std::isfinite(l_m[i]) || (i > 0 && !(l_m[i] > l_m[i - 1]))) {
      throw InputError(
          fmt::format("SpeedProfile: expected increasing l_m, got {} at {}", l_m[i], i));
    }
    if (!(speed_mps[i] >= 0.0 && speed_mps[i] <= kMaxSpeedMps)) {
      throw InputError(fmt::format("SpeedProfile: expected speeds in [0, {:g}] m/s, got {} at {}",
                                   kMaxSpeedMps, speed_mps[i], i));
    }
  }
  SpeedProfile p;
  p.l_m = l_m;
  p.speed_mps = speed_mps;
  return p;
}

// Columns of rows as numpy arrays: names[i] -> the i-th value of every row.
template <std::size_t N>
py::dict columns(const std::array<const char*, N>& names,
                 const std::vector<std::array<double, N>>& rows) {
  py::dict out;
  for (std::size_t c = 0; c < N; ++c) {
    py::array_t<double> column(static_cast<py::ssize_t>(rows.size()));
    auto data = column.mutable_unchecked<1>();
    for (std::size_t i = 0; i < rows.size(); ++i) data(static_cast<py::ssize_t>(i)) = rows[i][c];
    out[names[c]] = column;
  }
  return out;
}

template <std::size_t N>
std::array<const char*, N> c_names(const std::array<std::string_view, N>& names) {
  std::array<const char*, N> out{};
  for (std::size_t i = 0; i < N; ++i) out[i] = names[i].data();  // literals: NUL-terminated
  return out;
}

// A C++ text as a Python str; bytes that are not UTF-8 (a file's own, quoted in a name or a
// message) are replaced, where pybind11's strict conversion raised UnicodeDecodeError.
py::str text_of(const std::string& text) {
  PyObject* str =
      PyUnicode_DecodeUTF8(text.data(), static_cast<Py_ssize_t>(text.size()), "replace");
  if (str == nullptr) throw py::error_already_set();
  return py::reinterpret_steal<py::str>(str);
}

// A column of numbers as a numpy array.
template <class T>
py::array_t<T> array_of(const std::vector<T>& values) {
  py::array_t<T> column(static_cast<py::ssize_t>(values.size()));
  std::copy(values.begin(), values.end(), column.mutable_data());
  return column;
}

// What check() returns: feasible, worst_margin, the report and the per-sample requirements:
// pathcheck -o's columns in its order (requirements_csv_header), numbers as numpy arrays (the
// command an integer), worst_limit's names as a list.
py::dict check_result(const CheckReport& r, const Path& path) {
  py::dict d;
  d["feasible"] = r.feasible;
  d["worst_margin"] = r.worst_margin;
  d["report"] = text_of(format_check_report(r, path));
  const auto numbers = [&r](double Requirement::*field) {
    std::vector<double> values;
    values.reserve(r.samples.size());
    for (const Requirement& q : r.samples) values.push_back(q.*field);
    return array_of(values);
  };
  py::dict samples;
  samples["l_m"] = numbers(&Requirement::l_m);
  std::vector<std::int64_t> commands;
  for (const Requirement& q : r.samples) commands.push_back(q.command);
  samples["command"] = array_of(commands);
  samples["speed_mps"] = numbers(&Requirement::speed_mps);
  samples["accel_mps2"] = numbers(&Requirement::accel_mps2);
  samples["delta_T"] = numbers(&Requirement::delta_T);
  samples["tilt_rate_radps"] = numbers(&Requirement::tilt_rate_radps);
  samples["thrust_rate_1ps"] = numbers(&Requirement::thrust_rate_1ps);
  for (std::size_t i = 0; i < kLimitCount; ++i) {
    std::vector<double> margins;
    for (const Requirement& q : r.samples) margins.push_back(q.margins[i]);
    samples[py::str("margin_" + limit_name(kAllLimits[i]))] = array_of(margins);
  }
  py::list worst;
  for (const Requirement& q : r.samples) worst.append(limit_name(q.worst_limit()));
  samples["worst_limit"] = worst;
  d["samples"] = samples;
  return d;
}

py::dict path_samples(const Path& path) {
  std::vector<std::array<double, kPathColumnCount>> rows;
  rows.reserve(path.samples.size());
  for (const PathSample& s : path.samples) rows.push_back(path_row(s));
  return columns(path_columns(), rows);
}

py::dict sim_summary(const sim::SimSummary& s) {
  py::dict d;
  d["pch"] = s.pch;
  d["reached_end"] = s.reached_end;
  d["stopped"] = text_of(s.stopped);
  d["short_of_end"] = text_of(s.short_of_end);
  d["final_speed_mps"] = s.final_speed_mps;
  d["final_distance_m"] = s.final_distance_m;
  d["time_of_flight_s"] = s.time_of_flight_s;
  d["duration_s"] = s.duration_s;
  d["distance_m"] = s.distance_m;
  d["max_cross_track_m"] = s.max_cross_track_m;
  d["rms_cross_track_m"] = s.rms_cross_track_m;
  d["max_along_track_m"] = s.max_along_track_m;
  d["mean_speed_mps"] = s.mean_speed_mps;
  d["max_speed_mps"] = s.max_speed_mps;
  d["max_reference_speed_mps"] = s.max_reference_speed_mps;
  d["saturated_share"] = s.saturated_share;
  d["rate_limited_share"] = s.rate_limited_share;
  d["flown_m"] = s.flown_m;
  d["max_tilt_rate_radps"] = s.max_tilt_rate_radps;
  d["tilt_rate_limit_radps"] = s.tilt_rate_limit_radps;
  d["tilt_rate_over_limit_s"] = s.tilt_rate_over_limit_s;
  d["max_tilt_deg"] = s.max_tilt_deg;
  d["plant_steps"] = s.plant_steps;
  return d;
}

py::dict sim_sample(const sim::SimSample& s) {
  py::dict d;
  const SimLogRow row = sim_log_row(s);
  const auto& names = sim_log_columns();
  for (std::size_t i = 0; i < row.size(); ++i) d[py::str(std::string(names[i]))] = row[i];
  return d;
}

//! The commanded speed where none is given (pathsim's --speed default) [m/s].
constexpr double kDefaultSpeedMps = 5.0;

using Vector = std::array<double, 3>;
// A gust as Python gives it: (start_s, duration_s, (x, y, z) amplitude in N [m/s]).
using GustTuple = std::tuple<double, double, Vector>;

// The wind of the keyword arguments: steady, 1 - cos gusts, turbulence of sigma [m/s] (0: none)
// with its seed (default 1; a seed without turbulence is refused, as pathsim --seed is: it would
// change nothing).
sim::WindConfig wind_config(const Vector& wind_N_mps, const std::vector<GustTuple>& gusts,
                            double turbulence_sigma_mps, std::optional<std::uint64_t> given_seed,
                            const std::optional<std::string>& turbulence) {
  sim::WindConfig w;
  w.constant_N_mps = Eigen::Vector3d(wind_N_mps[0], wind_N_mps[1], wind_N_mps[2]);
  for (const auto& [start, duration, a] : gusts) {
    w.gusts.push_back({start, duration, Eigen::Vector3d(a[0], a[1], a[2])});
  }
  if (!(turbulence_sigma_mps >= 0.0 && turbulence_sigma_mps <= sim::kMaxTurbulenceSigmaMps)) {
    throw InputError(fmt::format("turbulence_sigma_mps: expected [0, {:g}] m/s, got {}",
                                 sim::kMaxTurbulenceSigmaMps, turbulence_sigma_mps));
  }
  if (given_seed && !turbulence && turbulence_sigma_mps == 0.0) {
    throw InputError(
        "seed seeds the turbulence; expected turbulence or turbulence_sigma_mps with it");
  }
  const std::uint64_t seed = given_seed.value_or(1);
  if (turbulence) {
    if (turbulence_sigma_mps != 0.0) {
      throw InputError("expected turbulence or turbulence_sigma_mps, not both");
    }
    w.turbulence = sim::parse_turbulence(*turbulence, seed, "turbulence");
  } else if (turbulence_sigma_mps > 0.0) {
    sim::Turbulence t;
    t.sigma_mps = turbulence_sigma_mps;
    t.seed = seed;
    w.turbulence = t;
  }
  return w;
}

// The simulation settings of the keyword arguments simulate() and Simulator() share; the paper's
// loop (pathsim --paper-loop) or today's defaults.
sim::SimConfig sim_config(double speed_mps, bool pch, std::optional<double> duration_s, int laps,
                          const sim::WindConfig& wind, double log_rate_hz,
                          bool paper_loop = false) {
  sim::SimConfig c = paper_loop ? sim::paper_loop_config() : sim::SimConfig{};
  c.speed = sim::ConstantSpeed{speed_mps};
  c.pch = pch;
  c.duration_s = duration_s;
  c.laps = laps;
  c.wind = wind;
  c.log_rate_hz = log_rate_hz;
  return c;
}

// A sweep's flights as columns, pathsim's sweep table's: flight, speed_mps and pch (swept or
// not), the other axes' values (seed as uint64, turbulence_mps a number, vehicle, gust and
// wind_mps as text), vmax_mps, and every summary figure as a numpy array.
py::dict sweep_columns(const sim::Sweep& sweep, const sim::SweepResult& result,
                       const sim::SimConfig& base, const std::vector<double>& vmax_mps) {
  py::dict out;
  const py::module_ numpy = py::module_::import("numpy");
  const py::object as_array = numpy.attr("asarray");
  // Numbers and flags as a numpy array, texts as a list.
  const auto column_of = [&as_array](const py::list& values) -> py::object {
    if (!values.empty() && py::isinstance<py::str>(values[0])) return values;
    return as_array(values);
  };
  std::vector<sim::SweepFlight> flights;
  std::vector<std::size_t> numbers;
  for (std::size_t i = 0; i < result.summaries.size(); ++i) {
    if (!result.summaries[i]) continue;
    flights.push_back(sim::sweep_flight(sweep, result.begin + i, base));
    numbers.push_back(result.begin + i);
  }
  out["flight"] = as_array(numbers);
  py::list speeds, pchs;
  for (const sim::SweepFlight& f : flights) {
    const auto* c = std::get_if<sim::ConstantSpeed>(&f.config.speed);
    speeds.append(c ? c->speed_mps : std::nan(""));
    pchs.append(f.config.pch);
  }
  out["speed_mps"] = as_array(speeds, "float64");
  out["pch"] = as_array(pchs, "bool");
  for (std::size_t a = 0; a < sweep.axes().size(); ++a) {
    const sim::SweepAxis& axis = sweep.axes()[a];
    if (axis.kind == sim::SweepKind::speed || axis.kind == sim::SweepKind::pch) continue;
    py::list values;
    for (const sim::SweepFlight& f : flights) {
      const std::size_t v = sweep.values_of(f.index)[a];
      if (axis.kind == sim::SweepKind::turbulence) {
        values.append(axis.numbers[v]);
      } else if (axis.kind == sim::SweepKind::seed) {
        values.append(std::stoull(axis.texts[v]));
      } else {
        values.append(axis.texts[v]);
      }
    }
    out[py::str(axis.column())] =
        axis.kind == sim::SweepKind::seed ? as_array(values, "uint64") : column_of(values);
  }
  std::vector<py::dict> summaries;
  std::vector<double> vmax;
  for (const sim::SweepFlight& f : flights) {
    summaries.push_back(sim_summary(*result.summaries[f.index - result.begin]));
    vmax.push_back(vmax_mps.at(f.vehicle));
  }
  out["vmax_mps"] = as_array(vmax);
  if (!summaries.empty()) {
    for (const auto& item : summaries.front()) {
      if (out.contains(item.first)) continue;  // (pch: the flight's, above)
      py::list column;
      for (const py::dict& d : summaries) column.append(d[item.first]);
      out[item.first] = column_of(column);
    }
  }
  // In the order of pathsim's table.
  std::string header = sweep_csv_header(sweep);
  header.pop_back();  // (its newline)
  py::dict ordered;
  for (const py::handle name : py::str(header).attr("split")(",")) {
    if (out.contains(name)) ordered[name] = out[name];
  }
  return ordered;
}

}  // namespace

PYBIND11_MODULE(qpath, m) {
  m.doc() =
      "qpath: curvature-continuous multirotor paths (compile a script), their feasibility for a "
      "vehicle (check, vmax, fit) and closed-loop flight (simulate, Simulator). NED frame, SI "
      "units; arrays are keyed by the CSV column names (x_m, delta_T, cross_track_m, ...).";
  m.attr("__version__") = kVersion;
  // qpath.InputError, its message as text_of gives it (register_exception's PyErr_SetString
  // raised it with no message where the message quoted bytes that are not UTF-8).
  static py::exception<InputError> input_error(m, "InputError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr thrown) {
    try {
      if (thrown) std::rethrow_exception(thrown);
    } catch (const InputError& e) {
      PyErr_SetObject(input_error.ptr(), text_of(e.what()).ptr());
    }
  });
  qpath::python::stop_calls_at_exit();  // (simulate and sweep stop when the interpreter exits)

  py::class_<Vehicle>(m, "Vehicle", "A multirotor's parameters (qpath/vehicle.hpp, SI units).")
      .def(py::init<>(), "The paper's vehicle (hummingbird).")
      .def_property(
          "name", [](const Vehicle& v) { return text_of(v.name); },
          [](Vehicle& v, const std::string& name) { v.name = name; }, "free text")
      .def_readwrite("a_z_mps2", &Vehicle::a_z_mps2,
                     "specific thrust at delta_T = 1, along z_B (< 0) [m/s^2]")
      .def_readwrite("delta_T_min", &Vehicle::delta_T_min, "minimum normalized thrust [-]")
      .def_readwrite("delta_T_max", &Vehicle::delta_T_max, "maximum normalized thrust, <= 1 [-]")
      .def_readwrite("c_d_1ps", &Vehicle::c_d_1ps, "linear drag, f = -c_d v_A (eq 15) [1/s]")
      .def_readwrite("gravity_mps2", &Vehicle::gravity_mps2, "[m/s^2], along +z of N")
      .def_readwrite("body_rate_max_radps", &Vehicle::body_rate_max_radps,
                     "limit on the tilt rate sqrt(p^2 + q^2) (eq 14) [rad/s]")
      .def_readwrite("thrust_rate_max_1ps", &Vehicle::thrust_rate_max_1ps,
                     "limit on |d delta_T / dt| [1/s]")
      .def_readwrite("motor_time_constant_s", &Vehicle::motor_time_constant_s,
                     "first-order motor lag [s]")
      .def_readwrite("rpm_max", &Vehicle::rpm_max, "rotor speed at delta_T = 1 [rpm]")
      .def_readwrite("rpm_min", &Vehicle::rpm_min, "lowest rotor speed [rpm] (display)")
      .def_readwrite("rate_loop_omega_radps", &Vehicle::rate_loop_omega_radps,
                     "inner rate loop natural frequency [rad/s]")
      .def_readwrite("rate_loop_zeta", &Vehicle::rate_loop_zeta, "inner rate loop damping [-]")
      .def_readwrite("wind_estimator_radps", &Vehicle::wind_estimator_radps,
                     "wind estimator bandwidth (0: off) [rad/s]")
      .def_property(
          "poles",
          [](const Vehicle& v) {
            return py::make_tuple(v.poles.omega_radps, v.poles.zeta, v.poles.real_radps);
          },
          [](Vehicle& v, const std::tuple<double, double, double>& p) {
            v.poles = {std::get<0>(p), std::get<1>(p), std::get<2>(p)};
          },
          "outer-loop error poles (omega_radps, zeta, real_radps) (eq 17)")
      .def("__repr__", [](const Vehicle& v) { return format_vehicle(v); });
  m.def(
      "load_vehicle",
      [](std::optional<std::string> file) { return file ? load_vehicle(*file) : Vehicle{}; },
      py::arg("file") = py::none(),
      "A vehicle from a YAML file (share/vehicles/*.yaml); none: the built-in hummingbird.");

  py::class_<Path>(m, "Path", py::dynamic_attr(), "A sampled, arclength-parameterized path.")
      .def_property_readonly("name", [](const Path& p) { return text_of(p.name); })
      .def_readonly("closed", &Path::closed)
      .def_readonly("step_m", &Path::step_m)
      .def_property_readonly("length_m", &Path::length_m)
      .def_property_readonly(
          "samples",
          [](const py::object& self) {
            // Built once (a path does not change), read-only: indexing them in a loop is cheap.
            const py::dict cache = self.attr("__dict__");
            if (!cache.contains("_samples")) {
              const py::dict samples = path_samples(self.cast<const Path&>());
              for (const auto& item : samples) item.second.attr("setflags")(false);
              cache["_samples"] = samples;
            }
            return cache["_samples"];
          },
          "The samples as read-only numpy arrays by path CSV column (l_m, x_m, ...).")
      .def("__len__", [](const Path& p) { return p.samples.size(); });

  m.def(
      "compile_script",
      [](const std::string& text_or_file, std::optional<double> step_m) {
        return without_gil([&] {  // (other Python threads run meanwhile)
          GenerateOptions options;
          options.step_m = step_m;
          if (names_file(text_or_file)) return load_path_input(text_or_file, options);
          return generate_path(solved_script(parse_script(text_or_file, "<string>"), options),
                               options);
        });
      },
      py::arg("text_or_file"), py::arg("step_m") = py::none(),
      "The path of a script (a file name, or the YAML text itself) or of a path CSV, as pathc "
      "compiles it: free values solved for the script's constraints (InputError if they cannot "
      "be met).");

  m.def(
      "check",
      [](const Path& path, Vehicle vehicle, double speed_mps, double margin) {
        validate_vehicle(vehicle);  // (a copy: Python may change its own meanwhile)
        CheckOptions options;
        options.margin = margin;
        CheckReport r;
        without_gil([&] { r = check_constant_speed(path, vehicle, speed_mps, options); });
        return check_result(r, path);
      },
      py::arg("path"), py::arg("vehicle"), py::arg("speed_mps"), py::arg("margin") = 0.0,
      "Checks the path at a constant speed (as pathcheck --speed): feasible, worst_margin, the "
      "report text and the per-sample requirements and margins (samples: pathcheck -o's columns).");
  py::class_<SpeedProfile>(m, "SpeedProfile",
                           "Speed as a function of arclength (pathcheck --profile-out's CSV): "
                           "l_m, speed_mps, and where planned accel_mps2, jerk_mps3.")
      .def(py::init(&profile_of), py::arg("l_m"), py::arg("speed_mps"),
           "A profile of your own: speeds [m/s] at increasing arclengths [m]; checked, timed "
           "and flown with v^2 linear between them (constant acceleration: flown_speed_at).")
      .def_property_readonly("l_m", [](const SpeedProfile& p) { return read_only_array(p.l_m); })
      .def_property_readonly("speed_mps",
                             [](const SpeedProfile& p) { return read_only_array(p.speed_mps); })
      .def_property_readonly("accel_mps2",
                             [](const SpeedProfile& p) { return read_only_array(p.accel_mps2); })
      .def_property_readonly("jerk_mps3",
                             [](const SpeedProfile& p) { return read_only_array(p.jerk_mps3); })
      .def("speed_at", &SpeedProfile::speed_at, py::arg("l_m"),
           "The speed column at arclength l_m [m/s] (linear, clamped to the ends): a planned "
           "profile's command.")
      .def("flown_speed_at", &SpeedProfile::flown_speed_at, py::arg("l_m"),
           "The speed flown at arclength l_m [m/s]: an unplanned profile's v^2 linear between "
           "its points (what check, trajectory and simulate use), clamped to the ends.")
      .def("__len__", [](const SpeedProfile& p) { return p.l_m.size(); });

  m.def(
      "speed_profile",
      [](const Path& path, Vehicle vehicle, double accel_max_mps2,
         std::optional<double> jerk_max_mps3, std::optional<double> start_speed_mps,
         std::optional<double> end_speed_mps, double margin, double speed_max_mps) {
        validate_vehicle(vehicle);
        SpeedProfileOptions options;
        options.accel_max_mps2 = accel_max_mps2;
        options.jerk_max_mps3 = jerk_max_mps3;
        options.start_speed_mps = start_speed_mps;
        options.end_speed_mps = end_speed_mps;
        options.margin = margin;
        options.speed_max_mps = speed_max_mps;
        SpeedProfileResult r;
        without_gil([&] { r = speed_profile(path, vehicle, options); });
        py::dict d;
        d["profile"] = std::move(r.profile);
        d["limit_speed_mps"] = read_only_array(r.limit_speed_mps);
        d["lap_time_s"] = r.lap_time_s;
        d["constant_speed_time_s"] = r.constant_speed_time_s;
        d["min_speed_mps"] = r.min_speed_mps;
        return d;
      },
      py::arg("path"), py::arg("vehicle"), py::arg("accel_max_mps2") = 2.0,
      py::arg("jerk_max_mps3") = py::none(), py::arg("start_speed_mps") = py::none(),
      py::arg("end_speed_mps") = py::none(), py::arg("margin") = 0.0,
      py::arg("speed_max_mps") = 40.0,
      "The fastest speed profile under the vehicle's limits and an acceleration (and jerk) limit "
      "(as pathcheck --profile-out): profile (a SpeedProfile), limit_speed_mps (the constant-speed "
      "limit at each sample), lap_time_s, constant_speed_time_s, min_speed_mps. start/end speeds "
      "are met exactly (InputError where they cannot be).");

  m.def(
      "check",
      [](const Path& path, Vehicle vehicle, const SpeedProfile& profile, double margin) {
        validate_vehicle(vehicle);  // (a copy: Python may change its own meanwhile)
        CheckOptions options;
        options.margin = margin;
        CheckReport r;
        without_gil([&] {
          r = check_progression(path, vehicle, progression_along(path, profile), options);
        });
        return check_result(r, path);
      },
      py::arg("path"), py::arg("vehicle"), py::arg("profile"), py::arg("margin") = 0.0,
      "Checks the path flown with a speed profile (as pathcheck --profile-in), with its "
      "accelerations: the same results as at a constant speed.");

  m.def(
      "trajectory",
      [](const Path& path, Vehicle vehicle, std::optional<double> speed_mps,
         const std::optional<SpeedProfile>& profile, double rate_hz, const std::string& yaw) {
        validate_vehicle(vehicle);  // (a copy: Python may change its own meanwhile)
        if (speed_mps.has_value() == profile.has_value()) {
          throw InputError("trajectory: expected speed_mps or profile (one of them)");
        }
        const std::optional<sim::YawMode> mode = sim::parse_yaw_mode(yaw);
        if (!mode)
          throw InputError(
              fmt::format("trajectory: expected yaw 'zero' or 'align', got '{}'", yaw));
        TrajectoryOptions options;
        options.rate_hz = rate_hz;
        options.yaw = *mode;
        std::vector<std::array<double, kTrajectoryColumnCount>> rows;
        without_gil([&] {
          const SpeedProfile flown = profile ? *profile : constant_speed_profile(path, *speed_mps);
          for (const TrajectorySample& s : time_parameterize(path, vehicle, flown, options)) {
            rows.push_back(trajectory_row(s));
          }
        });
        return columns(trajectory_columns(), rows);
      },
      py::arg("path"), py::arg("vehicle"), py::arg("speed_mps") = py::none(),
      py::arg("profile") = py::none(), py::arg("rate_hz") = 100.0, py::arg("yaw") = "zero",
      "The path flown at speed_mps or with a SpeedProfile, in time (as pathcheck --trajectory "
      "FILE.csv): numpy arrays by trajectory CSV column (t_s, l_m, l_dot_mps, x_m.., vx_mps.., "
      "ax_mps2.., jx_mps3.., yaw_deg, qw..qz (B -> N, FRD body), delta_T, delta_T_dot_1ps, "
      "p_radps, q_radps, r_radps) at rate_hz and at the end. yaw: 'zero' (zero yaw rate, body x "
      "along the start's direction) or 'align' (body x along the path).");

  m.def(
      "vmax",
      [](const Path& path, Vehicle vehicle, double margin) {
        validate_vehicle(vehicle);  // (a copy: Python may change its own meanwhile)
        DesignVelocityOptions options;
        options.margin = margin;
        DesignVelocityReport r;
        without_gil([&] { r = design_velocity(path, vehicle, options); });
        py::dict d;
        d["v_max_mps"] = r.v_max_mps;
        py::list intervals;
        for (const SpeedInterval& i : r.intervals)
          intervals.append(py::make_tuple(i.lo_mps, i.hi_mps));
        d["intervals"] = intervals;
        d["report"] = text_of(format_design_velocity(r, path));
        return d;
      },
      py::arg("path"), py::arg("vehicle"), py::arg("margin") = 0.0,
      "The feasible speeds of the path (as pathcheck --vmax): v_max_mps and the intervals.");

  m.def(
      "fit",
      [](const std::string& text_or_file, const Vehicle& vehicle, double speed_mps, double margin) {
        validate_vehicle(vehicle);
        FitTarget target{vehicle, {}};
        target.options.speed_mps = speed_mps;
        target.options.margin = margin;
        DesignResult r;
        Path fitted_path;
        without_gil([&] {
          r = design_path(script_from(text_or_file), SolveOptions{}, target);
          fitted_path = generate_path(r.script);
        });
        py::dict d;
        d["feasible"] = r.ok();
        d["worst_margin"] = r.check ? r.check->worst_margin : r.fit->worst_margin;
        d["script"] = text_of(format_script(r.script));
        d["path"] = std::move(fitted_path);
        d["report"] = text_of(format_design_report(r));
        return d;
      },
      py::arg("text_or_file"), py::arg("vehicle"), py::arg("speed_mps"), py::arg("margin") = 0.0,
      "Fits the script's curvature limits for a target speed (as pathc --speed, free values "
      "solved again after the fit): feasible (the limits keep the margin and the constraints are "
      "met), worst_margin, the fitted script (YAML, as pathc --fitted writes it) and its path.");

  m.def(
      "simulate",
      [](const Path& path, Vehicle vehicle, std::optional<double> speed_mps, bool pch,
         std::optional<double> duration_s, int laps, Vector wind_N_mps,
         std::vector<GustTuple> gusts, double turbulence_sigma_mps,
         std::optional<std::uint64_t> seed, const std::optional<std::string>& turbulence,
         double log_rate_hz, bool paper_loop, bool preview,
         const std::optional<SpeedProfile>& profile) {
        validate_vehicle(vehicle);  // (a copy: Python may change its own meanwhile)
        if (speed_mps && profile) {
          throw InputError(
              "simulate: speed_mps is a constant speed, profile a schedule of speeds; expected one "
              "of them");
        }
        const double speed = speed_mps.value_or(kDefaultSpeedMps);
        sim::SimConfig config =
            sim_config(speed, pch, duration_s, laps,
                       wind_config(wind_N_mps, gusts, turbulence_sigma_mps, seed, turbulence),
                       log_rate_hz, paper_loop);
        if (profile) {
          if (preview)
            throw InputError(
                "simulate: preview plans a constant speed; a profile is "
                "planned already (give one of them)");
          config.speed = *profile;
        }
        if (preview) {
          config.speed_limit = std::make_shared<const SpeedProfile>(
              without_gil([&] { return sim::preview_speed_limit(path, vehicle, {}, speed); }));
        }
        std::vector<SimLogRow> rows;
        std::optional<sim::SimSummary> s;
        run_interruptibly([&](const std::atomic<bool>& stop) {
          s = sim::fly_unless_stopped(
              path, vehicle, config, &stop,
              [&rows](const sim::SimSample& x) { rows.push_back(sim_log_row(x)); });
        });
        return py::make_tuple(sim_summary(*s), columns(c_names(sim_log_columns()), rows));
      },
      py::arg("path"), py::arg("vehicle"), py::arg("speed_mps") = py::none(), py::arg("pch") = true,
      py::arg("duration_s") = py::none(), py::arg("laps") = 1,
      py::arg("wind_N_mps") = Vector{0.0, 0.0, 0.0}, py::arg("gusts") = std::vector<GustTuple>{},
      py::arg("turbulence_sigma_mps") = 0.0, py::arg("seed") = py::none(),
      py::arg("turbulence") = py::none(), py::arg("log_rate_hz") = 100.0,
      py::arg("paper_loop") = false, py::arg("preview") = false, py::arg("profile") = py::none(),
      "Flies the path in closed loop (as pathsim; Ctrl-C stops it): (summary, log), the log as "
      "numpy arrays by sim CSV column (t_s, x_m, cross_track_m, delta_T, ...). speed_mps: the "
      "constant commanded speed (default 5 m/s); profile: fly this SpeedProfile (speed_profile()) "
      "instead (pathsim --profile-in; not both: InputError). Wind: steady "
      "wind_N_mps, gusts "
      "[(start_s, duration_s, (x, y, z))] (1 - cos), turbulence of turbulence_sigma_mps, seeded, "
      "or "
      "turbulence as pathsim --turbulence ('SIGMA[:L]', 'dryden:light', 'dryden:moderate:300'). "
      "paper_loop: the paper's closed loop (pathsim --paper-loop) instead of today's defaults. "
      "preview: never command more than the path's flyable speed ahead (pathsim --preview).");

  m.def(
      "sweep",
      [](const Path& path, const std::vector<std::string>& axes,
         const std::optional<Vehicle>& vehicle, std::optional<double> speed_mps,
         std::optional<bool> pch, int laps, std::optional<Vector> wind_N_mps,
         std::optional<std::vector<GustTuple>> gusts, double turbulence_sigma_mps,
         std::optional<std::uint64_t> seed, const std::optional<std::string>& turbulence,
         unsigned threads, bool preview) {
        const sim::Sweep sweep = sim::parse_sweep(axes);
        // An axis replaces its setting, as in pathsim: both at once would leave one unused.
        std::vector<sim::GivenSetting> given;
        for (const auto& [kind, name, is_given] :
             {std::tuple{sim::SweepKind::speed, "speed_mps", speed_mps.has_value()},
              {sim::SweepKind::pch, "pch", pch.has_value()},
              {sim::SweepKind::wind, "wind_N_mps", wind_N_mps.has_value()},
              {sim::SweepKind::gust, "gusts", gusts.has_value()},
              {sim::SweepKind::seed, "seed", seed.has_value()},
              {sim::SweepKind::vehicle, "vehicle", vehicle.has_value()}}) {
          if (is_given) given.push_back({kind, name});
        }
        sim::refuse_replaced_settings(sweep, given);
        std::vector<Vehicle> vehicles = {vehicle.value_or(Vehicle{})};
        if (const sim::SweepAxis* v = sweep.axis(sim::SweepKind::vehicle)) {
          vehicles.clear();
          for (const std::string& file : v->texts) vehicles.push_back(load_vehicle(file));
        }
        for (const Vehicle& v : vehicles) validate_vehicle(v);
        // (A seed seeds the turbulence: the flights' own or the swept one's.)
        const bool swept_turbulence = sweep.axis(sim::SweepKind::turbulence) != nullptr;
        if (seed && !swept_turbulence && !turbulence && turbulence_sigma_mps == 0.0) {
          throw InputError(
              "seed seeds the turbulence; expected turbulence, turbulence_sigma_mps or a "
              "turbulence axis with it");
        }
        const std::uint64_t seed_or_default = seed.value_or(1);
        const sim::SimConfig base = sim::sweep_base(
            sweep,
            sim_config(speed_mps.value_or(kDefaultSpeedMps), pch.value_or(true), std::nullopt, laps,
                       wind_config(wind_N_mps.value_or(Vector{0.0, 0.0, 0.0}),
                                   gusts.value_or(std::vector<GustTuple>{}), turbulence_sigma_mps,
                                   swept_turbulence ? std::nullopt : seed, turbulence),
                       100.0),
            seed_or_default);
        std::vector<double> vmax_mps;
        sim::SweepOptions options;
        options.threads = threads;
        if (preview) options.preview = sim::PreviewConfig{};
        sim::SweepResult result;
        run_interruptibly([&](const std::atomic<bool>& stop) {  // the flights run without Python
          options.stop = &stop;
          for (const Vehicle& v : vehicles) vmax_mps.push_back(design_velocity(path, v).v_max_mps);
          result = sim::run_sweep(path, vehicles, sweep, {}, base, options);
        });
        return sweep_columns(sweep, result, base, vmax_mps);
      },
      py::arg("path"), py::arg("axes"), py::arg("vehicle") = py::none(),
      py::arg("speed_mps") = py::none(), py::arg("pch") = py::none(), py::arg("laps") = 1,
      py::arg("wind_N_mps") = py::none(), py::arg("gusts") = py::none(),
      py::arg("turbulence_sigma_mps") = 0.0, py::arg("seed") = py::none(),
      py::arg("turbulence") = py::none(), py::arg("threads") = 0, py::arg("preview") = false,
      "Flies the product of the swept values (as pathsim --sweep), in parallel on `threads` "
      "threads (0: every core): axes like ['speed=6:13:0.5', 'seed=1:10', 'pch=on,off']. The "
      "other arguments are every flight's settings (as simulate's; vehicle default the built-in "
      "one, speed_mps 5, pch True, seed 1); an axis replaces its setting, and giving both is an "
      "InputError (as in pathsim). Returns the sweep table as columns, pathsim's: flight, "
      "speed_mps (swept or not), pch, the other axes (seed as uint64, vehicle, turbulence_mps, "
      "gust, wind_mps), vmax_mps and the summary's figures (max_cross_track_m, reached_end, ...); "
      "pandas.DataFrame(result) is the table. Each flight is simulate()'s with its values "
      "(preview: each previews, as simulate(preview=True)).");

  py::class_<sim::Simulator>(m, "Simulator",
                             "The closed loop one plant step (1 ms) at a time: step() until it "
                             "returns False; sample and summary between steps.")
      .def(py::init([](const Path& path, const Vehicle& vehicle, double speed_mps, bool pch,
                       std::optional<double> duration_s, int laps, Vector wind_N_mps,
                       std::vector<GustTuple> gusts, double turbulence_sigma_mps,
                       std::optional<std::uint64_t> seed,
                       const std::optional<std::string>& turbulence) {
             validate_vehicle(vehicle);
             return std::make_unique<sim::Simulator>(
                 path, vehicle,
                 sim_config(speed_mps, pch, duration_s, laps,
                            wind_config(wind_N_mps, gusts, turbulence_sigma_mps, seed, turbulence),
                            100.0));
           }),
           py::arg("path"), py::arg("vehicle"), py::arg("speed_mps") = 5.0, py::arg("pch") = true,
           py::arg("duration_s") = py::none(), py::arg("laps") = 1,
           py::arg("wind_N_mps") = Vector{0.0, 0.0, 0.0},
           py::arg("gusts") = std::vector<GustTuple>{}, py::arg("turbulence_sigma_mps") = 0.0,
           py::arg("seed") = py::none(), py::arg("turbulence") = py::none(),
           py::keep_alive<1, 2>())  // the simulator holds on to the path
      .def("reset", &sim::Simulator::reset, "Back to the start (hover at r(0)).")
      .def("step", &sim::Simulator::step,
           "Evaluates the current plant step and integrates to the next; False once over.")
      .def_property_readonly(
          "sample", [](const sim::Simulator& s) { return sim_sample(s.sample()); },
          "The step evaluated last, by sim CSV column (before the first step(): zeros, the "
          "attitude the identity, qw = 1).")
      .def_property_readonly(
          "summary", [](const sim::Simulator& s) { return sim_summary(s.summary()); },
          "The flight's figures so far.")
      .def_property_readonly(
          "state",
          [](const sim::Simulator& s) {
            const sim::PlantState& x = s.state();
            py::dict d;
            d["r_N_m"] = Vector{x.r_N.x(), x.r_N.y(), x.r_N.z()};
            d["v_N_mps"] = Vector{x.v_N.x(), x.v_N.y(), x.v_N.z()};
            d["q_NB"] = std::array<double, 4>{x.q_NB.w(), x.q_NB.x(), x.q_NB.y(), x.q_NB.z()};
            d["omega_B_radps"] = Vector{x.omega_B.x(), x.omega_B.y(), x.omega_B.z()};
            d["delta_T"] = x.delta_T;
            return d;
          },
          "The plant's state at the next step: r_N_m, v_N_mps, q_NB (w, x, y, z), omega_B_radps, "
          "delta_T.");
}
