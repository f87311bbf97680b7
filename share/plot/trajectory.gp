# Plots of a trajectory in time (pathcheck --trajectory FILE.csv): the path speed and the size of
# the acceleration, the body rates and the normalized thrust with its rate, against time.
#   gnuplot -e "csv='traj.csv'; out='plots/traj'; title='race track from hover'" trajectory.gp
# writes out_trajectory (.png and .svg).
if (!exists("csv") || !exists("out")) {
  print "usage: gnuplot -e \"csv='trajectory.csv'; out='prefix'\" trajectory.gp"
  exit status 2
}
if (!exists("title")) title = csv
dir = ""
do for [i = strlen(ARG0):1:-1] { if (ARG0[i:i] eq "/") { dir = ARG0[1:i]; break } }
load dir . "common.gp"
stats csv using "t_s" nooutput
stride = int(STATS_records / 4000) + 1
set xrange [0:STATS_max]
W = 1100; ML = 90; MR = 230; MT = 45; MB = 60
XLABEL = "time t [s]"

do for [f in "png svg"] {
  H = 850
  eval term(f)
  set output out . "_trajectory." . f
  set offsets 0, 0, graph 0.08, graph 0.08
  set multiplot title title . " - the trajectory and its feed-forward"
  unset title
  eval panel(1, 3); eval key_right(1, 3)
  set ylabel "[m/s], [m/s^2]"
  plot csv every stride using "t_s":"l_dot_mps" with lines lw 2 title "path speed", \
       "" every stride using "t_s":(sqrt(column("ax_mps2")**2 + column("ay_mps2")**2 + \
                                          column("az_mps2")**2)) with lines lw 2 title "|acceleration|"
  eval panel(2, 3); eval key_right(2, 3)
  set ylabel "body rates [rad/s]"
  plot csv every stride using "t_s":"p_radps" with lines lw 2 title "p (roll)", \
       "" every stride using "t_s":"q_radps" with lines lw 2 title "q (pitch)", \
       "" every stride using "t_s":"r_radps" with lines lw 2 title "r (yaw)"
  eval panel(3, 3); eval key_right(3, 3)
  set ylabel "thrust [-], [1/s]"
  plot csv every stride using "t_s":"delta_T" with lines lw 2 title "delta_T", \
       "" every stride using "t_s":"delta_T_dot_1ps" with lines lw 2 title "d delta_T/dt"
  unset multiplot
  set offsets 0, 0, 0, 0
  unset output
}
