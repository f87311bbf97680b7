#pragma once
// pathcheck's per-sample requirements as MCAP (share/doc/mcap.md), for Foxglove and PlotJuggler:
//   /check/requirements  qpath.Requirement: the requirements CSV's columns and numbers
//   /path/scene          foxglove.SceneUpdate: the path as a line strip in "ned", at time 0
//   /tf                  foxglove.FrameTransform: "ned" in "enu", at time 0
// Log time stands for arclength as in the path MCAP: 1 m = 1 s (path_log_time_ns).

#include "qpath/feasibility.hpp"
#include "qpath/io/mcap_writer.hpp"
#include "qpath/io/output_file.hpp"
#include "qpath/path.hpp"

namespace qpath {

//! The jsonschema of qpath.Requirement (the requirements CSV's columns).
std::string requirement_schema();

//! Writes a check's samples (needs keep_samples) and the path scene as a complete MCAP file; the
//! caller commits out.
McapStatistics write_requirements_mcap(const Path& path, const CheckReport& report, OutputFile& out,
                                       const McapOptions& options = {});

}  // namespace qpath
