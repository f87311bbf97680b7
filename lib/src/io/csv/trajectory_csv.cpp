#include "qpath/io/csv/trajectory_csv.hpp"

#include <cmath>
#include <iterator>

#include <fmt/format.h>

#include "qpath/rounding.hpp"

namespace qpath {

std::string trajectory_csv_header() {
  return "t_s,l_m,l_dot_mps,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,ax_mps2,ay_mps2,az_mps2,jx_mps3,"
         "jy_mps3,jz_mps3,yaw_deg,qw,qx,qy,qz,delta_T,delta_T_dot_1ps,p_radps,q_radps,r_radps";
}

void write_trajectory_csv(const std::vector<TrajectorySample>& samples, OutputFile& out) {
  fmt::memory_buffer buffer;
  fmt::format_to(std::back_inserter(buffer), "{}\n", trajectory_csv_header());
  const auto numbers = [&buffer](std::initializer_list<double> values) {
    for (const double v : values)
      fmt::format_to(std::back_inserter(buffer), ",{}", unsigned_zero(v));
  };
  const auto vector = [&numbers](const Eigen::Vector3d& v) { numbers({v.x(), v.y(), v.z()}); };
  for (const TrajectorySample& s : samples) {
    fmt::format_to(std::back_inserter(buffer), "{}", unsigned_zero(s.t_s));
    numbers({s.l_m, s.l_dot_mps});
    vector(s.r_N);
    vector(s.v_N);
    vector(s.a_N);
    vector(s.j_N);
    numbers({s.yaw_rad * 180.0 / M_PI, s.q_NB.w(), s.q_NB.x(), s.q_NB.y(), s.q_NB.z(), s.delta_T,
             s.delta_T_dot_1ps});
    vector(s.omega_B_radps);
    buffer.push_back('\n');
    if (buffer.size() > kOutputChunkBytes) {
      out.write({buffer.data(), buffer.size()});
      buffer.clear();
    }
  }
  out.write({buffer.data(), buffer.size()});
}

}  // namespace qpath
