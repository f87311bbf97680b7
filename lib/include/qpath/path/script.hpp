#pragma once
// A path script: a start pose, defaults and a list of turn commands (see README, "Script format").
// Plain data; reading it from YAML lives in io/yaml/script_yaml.hpp, turning it into a path in
// path_generator.hpp.

#include <optional>
#include <string>
#include <variant>
#include <vector>

#include <Eigen/Core>

#include "qpath/source_location.hpp"

namespace qpath {

//! Where the path starts and which way it points.
struct StartPose {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  //!< r(0) in N (NED) [m]
  double heading_deg = 0.0;  //!< direction of T(0) from north, clockwise seen from above [deg]
  double climb_deg = 0.0;    //!< angle of T(0) above the horizontal plane [deg]
  //! Start with the curvature filter settled on the first command (a path that begins inside a
  //! steady turn or helix, e.g. a circle that closes exactly); otherwise it starts at zero.
  bool settled = false;
};

//! The range of a path's sample step (a script's step_m, the tools' --step) [m].
inline constexpr double kMinStepM = 1e-6, kMaxStepM = 1e3;

//! Values used by every command unless the command overrides them.
struct Defaults {
  double kmax_1pm = 0.1;     //!< maximum (held) curvature of turns [1/m]; radius_m = 1/kmax
  double omega_n_1pm = 1.0;  //!< natural "frequency" of the curvature filter, eq 11 [1/m]
  double ramp_m = 0.0;       //!< length of the clothoid ramp into and out of each turn [m]
  double step_m = 0.01;      //!< sample spacing in arclength [m], in [kMinStepM, kMaxStepM]
};

//! Settings a command may override; unset means "use the script's default".
struct CommandOverrides {
  std::optional<double> kmax_1pm;     //!< [1/m]
  std::optional<double> omega_n_1pm;  //!< [1/m]
  std::optional<double> ramp_m;       //!< [m]
};

//! Fly straight: desired curvature zero.
struct Straight {
  double length_m = 0.0;  //!< (0, inf) [m]
};

//! Rotate the direction by angle about an axis in N (the turn plane's normal). Only the part of
//! the axis perpendicular to the direction at the turn's start counts
//! (share/doc/path-generation.md): the turn is planar, in the plane through T with that normal.
//! Positive angles turn right-handed about axis.
struct Turn {
  double angle_deg = 0.0;                             //!< nonzero [deg]
  Eigen::Vector3d axis_N = Eigen::Vector3d::UnitZ();  //!< default: down, so + is a right turn
};

//! Change the climb angle: a turn about the horizontal axis perpendicular to the direction.
//! Exactly one of the two is set.
struct Climb {
  std::optional<double> by_deg;  //!< change of climb angle, positive up [deg]
  std::optional<double> to_deg;  //!< climb angle to reach, (-90, 90) [deg]
};

//! A helix about an axis fixed in N: the direction rotates by angle about the axis while its
//! angle to the axis stays what it was at the start (so the climb angle is kept for a vertical
//! axis). Once the curvature filter has settled the path is an exact helix.
struct Helix {
  double angle_deg = 0.0;                             //!< rotation about the axis, nonzero [deg]
  double cylinder_radius_m = 0.0;                     //!< radius of the helix's cylinder [m]
  Eigen::Vector3d axis_N = Eigen::Vector3d::UnitZ();  //!< default: down (+ = clockwise from above)
};

using CommandKind = std::variant<Straight, Turn, Climb, Helix>;

//! A number of a command left for the solver (`{free: [MIN, MAX], start: VALUE}` in a script):
//! the command holds its current value (the start value until solved), this its range.
struct FreeRange {
  std::string key;       //!< as written: length_m, angle_deg, radius_m, kmax_1pm, by_deg,
                         //!< to_deg or cylinder_radius_m
  double min = 0.0;      //!< [unit of key]
  double max = 0.0;      //!< >= min [unit of key]
  SourceLocation where;  //!< the `{free: ...}` in the script
};

//! One entry of the script's command list.
struct Command {
  CommandKind kind;
  CommandOverrides overrides;
  SourceLocation where;         //!< the command in the script, for messages
  std::vector<FreeRange> free;  //!< its numbers the solver may choose (usually none)
};

//! A gate the path passes through, in the order of the script's list.
struct Gate {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  //!< in N (NED) [m]
  //! Direction of flight through the gate (unit, NED); unset: any.
  std::optional<Eigen::Vector3d> direction;
  double tolerance_m = 0.01;  //!< how close the path must pass [m]
  SourceLocation where;
};

//! Where and how the path must end; each part optional.
struct EndPose {
  std::optional<Eigen::Vector3d> position_m;  //!< r(L) in N (NED) [m]
  std::optional<double> heading_deg;          //!< direction of T(L) from north [deg]
  std::optional<double> climb_deg;            //!< angle of T(L) above the horizon [deg]
  SourceLocation where;
  bool any() const { return position_m || heading_deg || climb_deg; }
};

//! The value of a command's number named as in scripts (see FreeRange::key), e.g. its length_m.
double free_value(const Command& command, const std::string& key);
//! Sets that number (radius_m sets kmax_1pm = 1 / value).
void set_free_value(Command& command, const std::string& key, double value);

//! Name of a command's kind as written in scripts ("straight", "turn", "climb", "helix").
std::string command_name(const CommandKind& kind);

//! A whole script.
struct Script {
  std::string name;     //!< free text, optional
  bool closed = false;  //!< the path is meant to end where and how it starts (a lap)
  StartPose start;
  Defaults defaults;
  std::vector<Command> commands;
  std::vector<Gate> gates;  //!< constraints the solver meets (README, "Solving a path")
  EndPose end;
  SourceLocation where;         //!< the file, for messages
  SourceLocation closed_where;  //!< the `closed:` key, when given

  //! Number of free values over all commands.
  std::size_t free_count() const;
  //! True when the script asks for something a solver must meet or check: free values, gates,
  //! an end pose.
  bool has_constraints() const { return free_count() > 0 || !gates.empty() || end.any(); }
};

}  // namespace qpath
