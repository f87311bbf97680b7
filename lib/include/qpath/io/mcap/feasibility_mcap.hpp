#pragma once
// pathcheck's per-sample requirements as MCAP (share/doc/mcap.md), for Foxglove and PlotJuggler,
// in CDR or JSON (McapOptions::message_encoding; schema names CDR / JSON):
//   /check/requirements  qpath_msgs/msg/Requirement / qpath.Requirement: the requirements CSV's
//                        columns and numbers (float64, command int32, worst_limit a string)
//   /path/scene          the path as a line strip in "ned", at time 0 (as in the path MCAP)
//   /tf                  "ned" in "enu", at time 0
// Log time stands for arclength as in the path MCAP: 1 m = 1 s (path_log_time_ns).

#include "qpath/feasibility/feasibility.hpp"
#include "qpath/io/mcap/mcap_writer.hpp"
#include "qpath/io/output_file.hpp"
#include "qpath/path/path.hpp"

namespace qpath {

//! The jsonschema of qpath.Requirement (the requirements CSV's columns).
std::string requirement_schema();

//! The ros2msg definition of qpath_msgs/msg/Requirement (the same fields).
std::string requirement_ros2msg();

//! Writes a check's samples (needs keep_samples) and the path scene as a complete MCAP file; the
//! caller commits out.
McapStatistics write_requirements_mcap(const Path& path, const CheckReport& report, OutputFile& out,
                                       const McapOptions& options = {});

}  // namespace qpath
