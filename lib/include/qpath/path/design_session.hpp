#pragma once
// The interactive design loop of `pathc --interactive` (the paper's "interactive process"): add a
// command, see the path, check it against the vehicle, adjust. Pure: the session holds a script
// and answers one line at a time; reading lines, saving and plotting are the caller's.

#include <optional>
#include <string>
#include <vector>

#include "qpath/feasibility/curvature_fit.hpp"
#include "qpath/path/path.hpp"
#include "qpath/path/path_generator.hpp"
#include "qpath/path/path_solver.hpp"
#include "qpath/path/script.hpp"
#include "qpath/vehicle.hpp"

namespace qpath {

//! What the caller should do after a line, beyond printing the reply.
enum class SessionAction { kNone, kSave, kPlot, kQuit };

//! The answer to one line.
struct SessionReply {
  std::string text;  //!< to print (lines end in '\n'); may be empty
  bool ok = true;    //!< false: the line was rejected, nothing changed
  SessionAction action = SessionAction::kNone;
  std::string argument;  //!< file for kSave, folder for kPlot ("" = default)
};

//! What the session checks after every change (when vehicle and speed are both set), and the
//! largest path it builds.
struct SessionCheck {
  std::optional<Vehicle> vehicle;
  std::optional<double> speed_mps;  //!< [m/s]
  double margin = 0.0;              //!< relative margin the checks and 'fit' ask of every limit
  //! A change whose path would have more samples is rejected (pathc's --max-samples).
  std::size_t max_samples = GenerateOptions{}.max_samples;
  //! How the replies name the vehicle (pathc: "hummingbird (built in)" without --vehicle);
  //! empty: its name.
  std::string vehicle_label = {};
};

class DesignSession {
 public:
  //! A session that starts from a script (it may have no commands yet).
  explicit DesignSession(Script start, SessionCheck check = {});

  //! Handles one line: a command ("straight 40", "turn 90 axis 0 0 1 kmax 0.2", or YAML such as
  //! "turn: {angle_deg: 90}"), or undo, list, set, fit, free, fix, gate, gates, end, close,
  //! solve, save, plot, help, quit. While the script has free values and something to meet
  //! (gates, an end pose, closure), every change is solved for it before it is adopted.
  SessionReply handle(const std::string& line);

  const Script& script() const { return script_; }
  //! The path of the current script (empty while there are no commands).
  const Path& path() const { return compiled_.path; }

  //! The help text.
  static std::string help();

 private:
  SessionReply add_command(const std::string& line);
  SessionReply set(const std::vector<std::string>& words);
  SessionReply fit(const std::vector<std::string>& words);
  SessionReply undo();
  SessionReply list() const;
  SessionReply free_or_fix(const std::vector<std::string>& words);
  SessionReply gate(const std::vector<std::string>& words);
  SessionReply gates() const;
  SessionReply end_pose(const std::vector<std::string>& words);
  SessionReply close_path(const std::vector<std::string>& words);
  SessionReply solve(const std::vector<std::string>& words);
  // Compiles candidate (solved first when it has free values and constraints); on success it
  // becomes the script (the old one goes on the undo stack).
  SessionReply adopt(Script candidate, const std::string& what);
  // A script's path (empty without commands) and the generator's state at its end.
  struct Compiled {
    Path path;
    std::optional<GeneratorState> end;
  };
  Compiled compile(const Script& script) const;
  // The generator's and the solver's options: the script's step, the session's sample limit.
  GenerateOptions generate_options() const;
  SolveOptions solve_options() const;
  // Makes candidate and its path the script; the old one goes on the undo stack.
  void commit(Script candidate, Compiled compiled);
  // The fit's options for the session's speed and margin; throws InputError (naming verb) when
  // no vehicle or speed is set.
  FitOptions fit_options(const std::string& verb) const;
  std::string status() const;

  Script script_;
  Compiled compiled_;  // the script's
  std::vector<Script> undo_stack_;
  SessionCheck check_;
};

//! Translates the short form "turn 90 axis 0 0 1 radius 15" into the script's YAML form
//! "{turn: {angle_deg: 90, axis: [0, 0, 1], radius_m: 15}}". Lines that already contain ':' are
//! returned as they are. Throws InputError for an unknown command or a word without a value.
std::string command_line_to_yaml(const std::string& line);

}  // namespace qpath
