// Sweeps (issue: many flights): the axes as written, the product's order, shards that concatenate
// to the whole sweep, every flight the same alone or in any sweep on any number of threads, a
// stop that keeps the finished flights, the envelope's quantiles, and the table read back.
#include <catch2/catch.hpp>

#include <atomic>
#include <random>
#include <sstream>

#include <fmt/format.h>

#include "qpath/io/csv/sweep_csv.hpp"
#include "qpath/io/yaml/script_yaml.hpp"
#include "qpath/path/path_generator.hpp"
#include "qpath/sim/envelope.hpp"
#include "qpath/sim/sweep.hpp"
#include "qpath/sim/wind_spec.hpp"

using qpath::sim::SweepKind;

namespace {

// A short path, so that a flight takes milliseconds: a straight, a turn, a straight.
qpath::Path short_path() {
  return qpath::generate_path(
      qpath::parse_script("commands:\n"
                          "  - straight: {length_m: 15}\n"
                          "  - turn: {angle_deg: 90, radius_m: 8}\n"
                          "  - straight: {length_m: 15}\n",
                          "short.yaml"));
}

qpath::sim::Sweep sweep_of(const std::vector<std::string>& axes) {
  std::vector<qpath::sim::SweepAxis> parsed;
  for (const std::string& a : axes) parsed.push_back(qpath::sim::parse_sweep_axis(a));
  return qpath::sim::Sweep(parsed);
}

// Every figure of two summaries equal, bit for bit.
void require_same(const qpath::sim::SimSummary& a, const qpath::sim::SimSummary& b) {
  CHECK(a.reached_end == b.reached_end);
  CHECK(a.stopped == b.stopped);
  CHECK(a.max_cross_track_m == b.max_cross_track_m);
  CHECK(a.rms_cross_track_m == b.rms_cross_track_m);
  CHECK(a.max_along_track_m == b.max_along_track_m);
  CHECK(a.time_of_flight_s == b.time_of_flight_s);
  CHECK(a.distance_m == b.distance_m);
  CHECK(a.max_speed_mps == b.max_speed_mps);
  CHECK(a.saturated_share == b.saturated_share);
  CHECK(a.max_tilt_deg == b.max_tilt_deg);
  CHECK(a.final_distance_m == b.final_distance_m);
  CHECK(a.plant_steps == b.plant_steps);
}

qpath::sim::SimConfig turbulent_base() {
  qpath::sim::SimConfig base;
  base.wind.turbulence = qpath::sim::Turbulence{};
  base.wind.turbulence->sigma_mps = 0.5;
  return base;
}

}  // namespace

TEST_CASE("parse_sweep_axis: ranges, lists and their texts") {
  const auto speed = qpath::sim::parse_sweep_axis("speed=4:12:0.5");
  CHECK(speed.kind == SweepKind::speed);
  REQUIRE(speed.size() == 17);
  CHECK(speed.texts.front() == "4");
  CHECK(speed.texts[1] == "4.5");
  CHECK(speed.texts.back() == "12");
  CHECK(speed.numbers.back() == 12.0);
  // A step that is not a binary fraction: the texts are the decimal values, the numbers theirs.
  const auto tenth = qpath::sim::parse_sweep_axis("speed=1:2:0.1");
  REQUIRE(tenth.size() == 11);
  CHECK(tenth.texts[3] == "1.3");
  CHECK(tenth.numbers[3] == 1.3);
  CHECK(tenth.column() == "speed_mps");
  const auto seeds = qpath::sim::parse_sweep_axis("seed=1:50");
  REQUIRE(seeds.size() == 50);
  CHECK(seeds.texts[49] == "50");
  CHECK(qpath::sim::parse_sweep_axis("seed=7,3,9999999999999999999").texts[2] ==
        "9999999999999999999");
  const auto pch = qpath::sim::parse_sweep_axis("pch=on,off");
  CHECK(pch.numbers == std::vector<double>{1.0, 0.0});
  const auto gusts = qpath::sim::parse_sweep_axis("gust=10:3:0,5,0;none;2:1:1,0,0");
  REQUIRE(gusts.size() == 3);
  CHECK(gusts.texts[0] == "10:3:0,5,0");
  CHECK(qpath::sim::parse_sweep_axis("wind=1,0,0;0,2,0").size() == 2);
  CHECK(qpath::sim::parse_sweep_axis("vehicle=a.yaml,b.yaml").texts[1] == "b.yaml");
  CHECK(qpath::sim::parse_sweep_axis("turbulence=0:1:0.25").size() == 5);
}

TEST_CASE("parse_sweep_axis and parse_shard: bad input says what was expected") {
  using Catch::Contains;
  CHECK_THROWS_WITH(qpath::sim::parse_sweep_axis("velocity=1:2:1"), Contains("NAME one of speed"));
  CHECK_THROWS_WITH(qpath::sim::parse_sweep_axis("speed"), Contains("NAME=VALUES"));
  CHECK_THROWS_WITH(qpath::sim::parse_sweep_axis("speed=4:2:1"), Contains("A <= B"));
  CHECK_THROWS_WITH(qpath::sim::parse_sweep_axis("speed=4:8:0"), Contains("STEP > 0"));
  CHECK_THROWS_WITH(qpath::sim::parse_sweep_axis("speed=4,x"), Contains("expected a number"));
  CHECK_THROWS_WITH(qpath::sim::parse_sweep_axis("speed=-1,2"),
                    Contains("expected values in [0, 1000], got -1"));
  CHECK_THROWS_WITH(qpath::sim::parse_sweep_axis("turbulence=1,51"),
                    Contains("expected values in [0, 50], got 51"));
  CHECK_THROWS_WITH(qpath::sim::parse_sweep_axis("seed=1.5:3"), Contains("whole numbers"));
  CHECK_THROWS_WITH(qpath::sim::parse_sweep_axis("pch=yes"), Contains("on and/or off"));
  CHECK_THROWS_WITH(qpath::sim::parse_sweep_axis("gust=10:0:1,0,0"), Contains("duration"));
  CHECK_THROWS_WITH(qpath::sim::parse_sweep_axis("wind=1,0"), Contains("N,E,D"));
  // An axis's values are held: a million at most (a typo's 10^12 used to fill the memory).
  CHECK(qpath::sim::parse_sweep_axis("seed=1:1000000").size() == 1'000'000);
  CHECK_THROWS_WITH(
      qpath::sim::parse_sweep_axis("seed=1:1000001"),
      Contains("'1:1000001' has 1000001 values, more than the 1000000 an axis may have; "
               "expected a shorter range"));
  CHECK_THROWS_WITH(qpath::sim::parse_sweep_axis("speed=1:1000:1e-9"),
                    Contains("has 999000000000 values, more than the 1000000 an axis may have; "
                             "expected a larger step or a shorter range"));
  CHECK_THROWS_WITH(qpath::sim::parse_sweep_axis("seed=0:9999999999999999999"),
                    Contains("more than the 1000000"));
  CHECK_THROWS_WITH(sweep_of({"speed=1,2", "speed=3"}), Contains("swept twice"));
  // A value given twice would fly the same flights twice (5 and 5.0 are one value as the table
  // writes it); a step below the table's 12 digits would write two flights as one value.
  CHECK_THROWS_WITH(qpath::sim::parse_sweep_axis("speed=5,6,5.0"),
                    Contains("'5,6,5.0' has the value 5 twice; expected each value once"));
  CHECK_THROWS_WITH(qpath::sim::parse_sweep_axis("speed=1:1.00000000001:1e-12"),
                    Contains("steps below the table's 12 digits (1 twice)"));
  CHECK_THROWS_WITH(qpath::sim::parse_sweep_axis("seed=3,4,03"), Contains("the value 3 twice"));
  CHECK_THROWS_WITH(qpath::sim::parse_sweep_axis("turbulence=0,-0"), Contains("the value 0 twice"));
  CHECK(qpath::sim::parse_sweep_axis("turbulence=-0").texts.front() == "0");
  CHECK_THROWS_WITH(qpath::sim::parse_sweep_axis("pch=on,off,on"), Contains("the value on twice"));
  CHECK_THROWS_WITH(qpath::sim::parse_sweep_axis("gust=none;none"),
                    Contains("the value none twice"));
  // Winds and gusts by their numbers, vehicle files by the file (they were compared as written,
  // and wind=1,0,0;1.0,0,0 flew every flight twice).
  CHECK_THROWS_WITH(qpath::sim::parse_sweep_axis("wind=1,0,0;2,0,0;1.0,0,0"),
                    Contains("the value 1,0,0 twice (1,0,0 and 1.0,0,0)"));
  CHECK_THROWS_WITH(qpath::sim::parse_sweep_axis("wind=0,-0,0;0,0,0"), Contains("twice"));
  CHECK_THROWS_WITH(qpath::sim::parse_sweep_axis("gust=1:2:3,0,0;1.0:2:3e0,0,0"),
                    Contains("the value 1:2:3,0,0 twice"));
  CHECK(qpath::sim::parse_sweep_axis("gust=1:2:3,0,0;1:2.5:3,0,0;none").size() == 3);
  CHECK(qpath::sim::parse_sweep_axis("wind=1,0,0;1,0,1e-300").size() == 2);
  const std::string share = std::string(QPATH_SOURCE_DIR) + "/share";
  CHECK_THROWS_WITH(qpath::sim::parse_sweep_axis("vehicle=" + share + "/vehicles/racer.yaml," +
                                                 share + "/../share/vehicles/racer.yaml"),
                    Contains("twice"));
  CHECK(qpath::sim::parse_sweep_axis("vehicle=" + share + "/vehicles/racer.yaml," + share +
                                     "/vehicles/hummingbird.yaml")
            .size() == 2);
  CHECK(qpath::sim::parse_sweep_axis("speed=1:2:0.1").size() == 11);
  CHECK(qpath::sim::parse_sweep_axis("vehicle=a.yaml,b.yaml").size() == 2);
  // The turbulence axis is the Gauss-Markov sigma: over Dryden turbulence it is refused.
  qpath::sim::SimConfig dryden;
  dryden.wind.turbulence = qpath::sim::parse_turbulence("dryden:light", 1);
  CHECK_THROWS_WITH(qpath::sim::sweep_flight(sweep_of({"turbulence=1,2"}), 0, dryden),
                    Contains("not Dryden"));
  CHECK_THROWS_WITH(qpath::sim::parse_shard("3/3"), Contains("0 <= I < N"));
  CHECK_THROWS_WITH(qpath::sim::parse_shard("1"), Contains("I/N"));
  CHECK_THROWS_WITH(qpath::sim::parse_shard("a/2"), Contains("I/N"));
  const auto shard = qpath::sim::parse_shard("2/8");
  CHECK(shard.index == 2);
  CHECK(shard.count == 8);
}

TEST_CASE("Sweep: the product in nested-loop order, the last axis fastest") {
  const qpath::sim::Sweep sweep = sweep_of({"speed=4,5,6", "pch=on,off", "seed=1:4"});
  REQUIRE(sweep.flights() == 24);
  std::size_t flight = 0;
  for (std::size_t s = 0; s < 3; ++s) {
    for (std::size_t p = 0; p < 2; ++p) {
      for (std::size_t k = 0; k < 4; ++k, ++flight) {
        CHECK(sweep.values_of(flight) == std::vector<std::size_t>{s, p, k});
      }
    }
  }
  // The values reach the flight's config.
  const qpath::sim::SweepFlight f = qpath::sim::sweep_flight(sweep, 13, turbulent_base());
  CHECK(std::get<qpath::sim::ConstantSpeed>(f.config.speed).speed_mps == 5.0);
  CHECK_FALSE(f.config.pch);
  CHECK(f.config.wind.turbulence->seed == 2);
  CHECK(f.config.wind.turbulence->sigma_mps == 0.5);
  // A seed is the turbulence's: without turbulence it is refused.
  CHECK_THROWS_WITH(qpath::sim::sweep_flight(sweep, 0, {}), Catch::Contains("--turbulence"));
  // A turbulence axis supplies the turbulence for the seeds.
  const qpath::sim::Sweep both = sweep_of({"turbulence=0.3,0.6", "seed=5,6"});
  const qpath::sim::SweepFlight g = qpath::sim::sweep_flight(both, 3, {});
  CHECK(g.config.wind.turbulence->sigma_mps == 0.6);
  CHECK(g.config.wind.turbulence->seed == 6);
  const qpath::sim::Sweep gusts = sweep_of({"gust=none;1:2:0,3,0"});
  CHECK(qpath::sim::sweep_flight(gusts, 0, {}).config.wind.gusts.empty());
  CHECK(qpath::sim::sweep_flight(gusts, 1, {}).config.wind.gusts.at(0).amplitude_N_mps.y() == 3.0);
}

TEST_CASE("Shard: N contiguous slices that together are every flight once, seeded") {
  std::mt19937 random(14);
  std::uniform_int_distribution<std::size_t> flights(0, 5000), shards(1, 300);
  for (int trial = 0; trial < 200; ++trial) {
    const std::size_t total = flights(random), n = shards(random);
    std::size_t next = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const qpath::sim::Shard shard{i, n};
      REQUIRE(shard.begin(total) == next);
      REQUIRE(shard.end(total) >= shard.begin(total));
      // As even as whole flights allow.
      const std::size_t size = shard.end(total) - shard.begin(total);
      CHECK(size >= total / n);
      CHECK(size <= total / n + 1);
      next = shard.end(total);
    }
    CHECK(next == total);
  }
}

TEST_CASE("run_sweep: each flight is simulate()'s, on any number of threads and in any sweep") {
  const qpath::Path path = short_path();
  const qpath::Vehicle vehicle;
  const qpath::sim::SimConfig base = turbulent_base();
  const qpath::sim::Sweep sweep = sweep_of({"speed=6,9", "seed=1:3", "pch=on,off"});
  std::vector<qpath::sim::SweepResult> results;
  for (const unsigned threads : {1u, 2u, 5u}) {
    qpath::sim::SweepOptions options;
    options.threads = threads;
    results.push_back(qpath::sim::run_sweep(path, {vehicle}, sweep, {}, base, options));
    REQUIRE(results.back().complete());
    REQUIRE(results.back().summaries.size() == 12);
  }
  for (std::size_t i = 0; i < 12; ++i) {
    INFO("flight " << i);
    const qpath::sim::SweepFlight flight = qpath::sim::sweep_flight(sweep, i, base);
    const qpath::sim::SimSummary alone = qpath::sim::simulate(path, vehicle, flight.config);
    for (const auto& r : results) require_same(*r.summaries[i], alone);
  }
  // Flight 7 (9 m/s, seed 1, PCH off) in a sweep of other axes, in another order.
  const qpath::sim::Sweep other = sweep_of({"pch=off,on", "seed=3,2,1", "speed=9"});
  const qpath::sim::SweepResult r = qpath::sim::run_sweep(path, {vehicle}, other, {}, base, {});
  require_same(*r.summaries[2], *results[0].summaries[7]);
  // The turbulence really differs between seeds (else the test would prove little).
  CHECK(results[0].summaries[0]->max_cross_track_m != results[0].summaries[2]->max_cross_track_m);
}

TEST_CASE("run_sweep: shards fly their own flights; a stop keeps the finished ones") {
  const qpath::Path path = short_path();
  const qpath::sim::Sweep sweep = sweep_of({"speed=5:9:1", "pch=on,off"});
  const qpath::sim::SweepResult whole = qpath::sim::run_sweep(path, {{}}, sweep, {}, {}, {});
  std::size_t next = 0;
  for (std::size_t i = 0; i < 3; ++i) {
    const qpath::sim::SweepResult part = qpath::sim::run_sweep(path, {{}}, sweep, {i, 3}, {}, {});
    CHECK(part.begin == next);
    for (std::size_t k = 0; k < part.summaries.size(); ++k) {
      require_same(*part.summaries[k], *whole.summaries[next + k]);
    }
    next += part.summaries.size();
  }
  CHECK(next == sweep.flights());
  // A stop set after the third flight: no new flights, the three (and those already running)
  // are kept.
  std::atomic<bool> stop{false};
  qpath::sim::SweepOptions options;
  options.threads = 1;
  options.stop = &stop;
  options.on_flight = [&stop](std::size_t done, std::size_t) {
    if (done == 3) stop = true;
  };
  const qpath::sim::SweepResult stopped = qpath::sim::run_sweep(path, {{}}, sweep, {}, {}, options);
  CHECK_FALSE(stopped.complete());
  CHECK(stopped.flown() == 3);
  for (std::size_t k = 0; k < 3; ++k) require_same(*stopped.summaries[k], *whole.summaries[k]);
  // A bad value fails before any flight: a vehicle list of the wrong size, a negative speed.
  CHECK_THROWS(qpath::sim::run_sweep(path, {{}, {}}, sweep, {}, {}, {}));
}

TEST_CASE("quantile and flight_envelope: numpy's type 7, grouped by vehicle, PCH and speed") {
  using qpath::sim::quantile;
  CHECK(quantile({4.0, 1.0, 3.0, 2.0}, 0.5) == 2.5);
  CHECK(quantile({1, 2, 3, 4, 5, 6, 7, 8, 9, 10}, 0.95) == Approx(9.55).epsilon(1e-15));
  CHECK(quantile({1, 2, 3}, 1.0) == 3.0);
  CHECK(quantile({5.0}, 0.95) == 5.0);
  // numpy's own arithmetic to the last bit: from t = 0.5 on it interpolates from the upper end
  // (a + t (b - a) gave 443.741876220703 and 15.42579817771911 here; numpy 1.24, exact inputs).
  CHECK(quantile({516.97265625, 7.54681396484375, 28.7674560546875, 0.023725956678390503}, 0.95) ==
        443.7418762207029);
  CHECK(
      quantile({0.20899701118469238, 0.8360605239868164, 18.000457763671875, 0.013500899076461792},
               0.95) == 15.425798177719109);
  CHECK(quantile({1.0, INFINITY}, 0.95) == INFINITY);  // toward a diverged flight
  CHECK(std::isnan(quantile({}, 0.5)));
  CHECK(std::isinf(quantile({1.0, NAN}, 1.0)));
  // Against a brute-force count on seeded random samples: with h = p (n - 1), the p-quantile
  // lies between the floor(h)-th and ceil(h)-th smallest values (from 0).
  std::mt19937 random(95);
  std::uniform_real_distribution<double> value(0.0, 10.0);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<double> v(1 + trial);
    for (double& x : v) x = value(random);
    for (const double p : {0.0, 0.25, 0.5, 0.95, 1.0}) {
      const double q = quantile(v, p);
      const auto below = std::count_if(v.begin(), v.end(), [q](double x) { return x < q; });
      const auto at_most = std::count_if(v.begin(), v.end(), [q](double x) { return x <= q; });
      const double h = p * static_cast<double>(v.size() - 1);
      CHECK(static_cast<double>(below) <= std::ceil(h - 1e-9));
      CHECK(static_cast<double>(at_most) >= std::floor(h + 1e-9) + 1.0);
    }
  }
  std::vector<qpath::sim::EnvelopeFlight> flights;
  for (int seed = 0; seed < 10; ++seed) {
    for (const bool pch : {false, true}) {
      for (const double speed : {8.0, 6.0}) {
        flights.push_back({"", pch, speed, speed * (pch ? 0.1 : 1.0) + seed, seed != 9, 9.4});
      }
    }
  }
  const auto points = qpath::sim::flight_envelope(flights);
  REQUIRE(points.size() == 4);
  CHECK(points[0].pch);
  CHECK(points[0].speed_mps == 6.0);
  CHECK(points[1].speed_mps == 8.0);
  CHECK_FALSE(points[2].pch);
  CHECK(points[0].flights == 10);
  CHECK(points[0].reached == 9);
  CHECK(points[0].median_cross_track_m == Approx(0.6 + 4.5));
  CHECK(points[0].p95_cross_track_m == Approx(0.6 + 8.55));
  CHECK(points[3].max_cross_track_m == 8.0 + 9.0);
  CHECK(points[3].vmax_mps == 9.4);
}

TEST_CASE("sweep table: why a flight that flew on did not reach the end, and its end") {
  // The row said reached_end 0 with an empty 'stopped', where the flight's summary said why.
  const qpath::Path path = short_path();
  qpath::sim::SimConfig base;
  base.duration_s = 2.0;
  const qpath::sim::Sweep sweep = sweep_of({"speed=6,8"});
  const qpath::sim::SweepResult result = qpath::sim::run_sweep(path, {{}}, sweep, {}, base, {});
  for (std::size_t i = 0; i < 2; ++i) {
    const qpath::sim::SimSummary& s = *result.summaries[i];
    const std::string row =
        qpath::sweep_csv_row(sweep, qpath::sim::sweep_flight(sweep, i, base), s, 9.0);
    INFO(row);
    REQUIRE_FALSE(s.reached_end);
    CHECK_THAT(s.short_of_end, Catch::StartsWith("flew the set duration of 2 s"));
    CHECK(row.find(",0,," + s.short_of_end + ",") != std::string::npos);  // (no comma: unquoted)
    CHECK(s.final_speed_mps > 3.0);  // (still speeding up from hover)
    CHECK(row.find(fmt::format(",{},{},", s.final_distance_m, s.final_speed_mps)) !=
          std::string::npos);
  }
}

TEST_CASE("sweep table: exact numbers, quoted values, read back for the envelope") {
  const qpath::Path path = short_path();
  const qpath::sim::SimConfig base = turbulent_base();
  const qpath::sim::Sweep sweep =
      sweep_of({"speed=6,8", "gust=none;1:1:0,2,0", "seed=1,2", "pch=on,off"});
  const qpath::sim::SweepResult result = qpath::sim::run_sweep(path, {{}}, sweep, {}, base, {});
  const std::string header = qpath::sweep_csv_header(sweep);
  CHECK(header.rfind("flight,speed_mps,pch,gust,seed,vmax_mps,reached_end,stopped,short_of_end,",
                     0) == 0);
  CHECK(header.find(",final_distance_m,final_speed_mps,plant_steps\n") != std::string::npos);
  const qpath::sim::SweepFlight flight = qpath::sim::sweep_flight(sweep, 5, base);
  const std::string row = qpath::sweep_csv_row(sweep, flight, *result.summaries[5], 9.25);
  CHECK(row.rfind("5,6,off,\"1:1:0,2,0\",1,9.25,", 0) == 0);
  // The numbers read back as the very doubles.
  const std::string max_text = fmt::format("{}", result.summaries[5]->max_cross_track_m);
  CHECK(std::stod(max_text) == result.summaries[5]->max_cross_track_m);
  CHECK(row.find("," + max_text + ",") != std::string::npos);
  // Two shards' tables one after the other read as the whole sweep's flights.
  std::string tables;
  for (std::size_t i = 0; i < 2; ++i) {
    const qpath::sim::SweepResult part = qpath::sim::run_sweep(path, {{}}, sweep, {i, 2}, base, {});
    tables += qpath::sweep_csv_header(sweep);
    for (std::size_t k = 0; k < part.summaries.size(); ++k) {
      tables += qpath::sweep_csv_row(sweep, qpath::sim::sweep_flight(sweep, part.begin + k, base),
                                     *part.summaries[k], 9.25);
    }
  }
  std::istringstream in(tables);
  const auto read = qpath::read_sweep_table(in, "tables.csv");
  const auto direct = qpath::envelope_flights(sweep, result, base, {9.25});
  REQUIRE(read.size() == direct.size());
  for (std::size_t i = 0; i < read.size(); ++i) {
    CHECK(read[i].pch == direct[i].pch);
    CHECK(read[i].speed_mps == direct[i].speed_mps);
    CHECK(read[i].max_cross_track_m == direct[i].max_cross_track_m);
    CHECK(read[i].reached_end == direct[i].reached_end);
  }
  // An incomplete table is refused, with where.
  std::istringstream incomplete(header + qpath::sweep_csv_incomplete_note(0, 16));
  CHECK_THROWS_WITH(qpath::read_sweep_table(incomplete, "part.csv"),
                    Catch::StartsWith("part.csv:2:1:") && Catch::Contains("incomplete"));
  std::istringstream wrong("t_s,x_m\n0,1\n");
  CHECK_THROWS_WITH(qpath::read_sweep_table(wrong, "log.csv"), Catch::Contains("sweep table"));
  // Each flight's row once: one deleted between others, or repeated, is named (the two tables'
  // lines: a header, flights 0-7, a header, flights 8-15).
  std::vector<std::string> lines;
  for (std::size_t at = 0; at < tables.size();) {
    const std::size_t end = tables.find('\n', at) + 1;
    lines.push_back(tables.substr(at, end - at));
    at = end;
  }
  REQUIRE(lines.size() == 18);
  const auto joined = [&](std::size_t skip, std::size_t twice) {
    std::string text;
    for (std::size_t i = 0; i < lines.size(); ++i) {
      if (i != skip) text += lines[i];
      if (i == twice) text += lines[i];
    }
    return text;
  };
  std::istringstream deleted(joined(4, lines.size()));
  CHECK_THROWS_WITH(qpath::read_sweep_table(deleted, "tables.csv"),
                    Catch::StartsWith("tables.csv: no row of flight 3, though flight 4 is there"));
  std::istringstream repeated(joined(lines.size(), 4));
  CHECK_THROWS_WITH(qpath::read_sweep_table(repeated, "tables.csv"),
                    Catch::StartsWith("tables.csv:6:1: flight 3 twice (its row is at line 5 too)"));
  // A header alone is no envelope of 0 flights, and a flight of a speed profile (no constant
  // speed) is named as such.
  std::istringstream header_only(header);
  CHECK_THROWS_WITH(qpath::read_sweep_table(header_only, "none.csv"),
                    Catch::StartsWith("none.csv: a sweep table without flights"));
  // (The row starts "5,6,off,": its speed field emptied.)
  std::istringstream profile_flight(header + row.substr(0, 2) + row.substr(3));
  CHECK_THROWS_WITH(qpath::read_sweep_table(profile_flight, "profile.csv"),
                    Catch::StartsWith("profile.csv:2:3:") &&
                        Catch::Contains("a flight without a constant speed"));
}
