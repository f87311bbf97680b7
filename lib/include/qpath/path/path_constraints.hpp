#pragma once
// What a script asks of its whole path beyond its commands, as residuals that are zero when it
// holds: closure (`closed: true` with free values), gates passed in order, an end pose. Pure: a
// script and its generated path in, numbers out. The solver (path_solver.hpp) drives them to
// zero; pathc reports them.

#include <string>
#include <vector>

#include "qpath/path/path.hpp"
#include "qpath/path/script.hpp"

namespace qpath {

//! One constraint's residual.
struct ConstraintResidual {
  std::string name;            //!< e.g. "gate 2 position", "closure direction"
  SourceLocation where;        //!< the gate, `end:` or `closed:` in the script
  std::vector<double> values;  //!< the residual components [m, or rad for directions]
  int dimension = 0;           //!< independent equations it stands for (<= values.size())
  double tolerance = 0.0;      //!< met when |values| <= tolerance [m or rad]
  bool angular = false;        //!< values are angles [rad] (else lengths [m])
  double l_m = 0.0;            //!< where on the path it applies (gates: the passage) [m]

  //! |values| (Euclidean norm).
  double error() const;
  bool met() const { return error() <= tolerance; }
  //! "residual 0.2 m (tolerance 0.01) NOT MET" (angles in deg).
  std::string text() const;
};

//! The residuals of every constraint of the script on its path, in the script's order: closure
//! (position, direction) when closed and free values exist, each gate (position across the
//! path at its passage, and direction when given), the end (position, heading, climb).
//! A gate's passage is the point nearest to it after the previous gate's.
std::vector<ConstraintResidual> constraint_residuals(const Script& script, const Path& path);

//! How many residual components constraint_residuals gives for the script's (non-empty) paths,
//! known without a path.
std::size_t residual_component_count(const Script& script);

}  // namespace qpath
