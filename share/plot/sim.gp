# Plots of a pathsim log CSV: desired path against the flown track, speeds, thrust and rpm, and
# the cross-track error over time. With csv2 (a second log, e.g. pathsim --compare without PCH)
# both flights are drawn, labelled label1 and label2.
#   gnuplot -e "csv='flight.csv'; out='plots/flight'" share/plot/sim.gp
#   gnuplot -e "csv='pch.csv'; csv2='nopch.csv'; label1='PCH'; label2='no PCH'; out='plots/cmp'" sim.gp
# writes out_track, out_speed, out_thrust and out_cross_track (.png and .svg).
if (!exists("csv") || !exists("out")) {
  print "usage: gnuplot -e \"csv='log.csv'; out='prefix'\" sim.gp"
  exit status 2
}
if (!exists("title")) title = csv
if (!exists("label1")) label1 = "flown"
if (!exists("label2")) label2 = "flown (2)"
two = exists("csv2")
set datafile separator ","
set grid
set key top right opaque box
stats csv using "t_s" nooutput
stride = int(STATS_records / 4000) + 1
speed = 'sqrt(column("vx_mps")**2 + column("vy_mps")**2 + column("vz_mps")**2)'

do for [f in "png svg"] {
  if (f eq "png") { set terminal pngcairo size 1100,800 font ",11" noenhanced }
  if (f eq "svg") { set terminal svg size 1100,800 font ",11" noenhanced }

  set output out . "_track." . f
  set title title . " - desired path and flown track, top view"
  set xlabel "east y [m]"
  set ylabel "north x [m]"
  set size ratio -1
  if (two) {
    plot csv every stride using "y_ref_m":"x_ref_m" with lines lw 4 lc rgb "#bbbbbb" title "reference on the path", \
         "" every stride using "y_m":"x_m" with lines lw 2 lc rgb "#1f77b4" title label1, \
         csv2 every stride using "y_m":"x_m" with lines lw 2 lc rgb "#d62728" title label2
  } else {
    plot csv every stride using "y_ref_m":"x_ref_m" with lines lw 4 lc rgb "#bbbbbb" title "reference on the path", \
         "" every stride using "y_m":"x_m" with lines lw 2 lc rgb "#1f77b4" title label1
  }
  set size noratio

  set output out . "_speed." . f
  set title title . " - commanded, reference and actual speed"
  set xlabel "time t [s]"
  set ylabel "speed [m/s]"
  set yrange [0:*]
  set offsets 0, 0, 1, 0
  if (two) {
    plot csv every stride using "t_s":"speed_cmd_mps" with lines lw 2 dt 2 lc rgb "black" title "commanded", \
         "" every stride using "t_s":"ldot_mps" with lines lw 2 lc rgb "#2ca02c" title "reference l_dot (" . label1 . ")", \
         "" every stride using "t_s":(@speed) with lines lw 2 lc rgb "#1f77b4" title "actual (" . label1 . ")", \
         csv2 every stride using "t_s":(@speed) with lines lw 2 lc rgb "#d62728" title "actual (" . label2 . ")"
  } else {
    plot csv every stride using "t_s":"speed_cmd_mps" with lines lw 2 dt 2 lc rgb "black" title "commanded", \
         "" every stride using "t_s":"ldot_mps" with lines lw 2 lc rgb "#2ca02c" title "reference l_dot", \
         "" every stride using "t_s":(@speed) with lines lw 2 lc rgb "#1f77b4" title "actual |v|"
  }

  set yrange [*:*]
  set offsets 0, 0, 0, 0
  set output out . "_thrust." . f
  set multiplot layout 2,1 title title . " - thrust and rotor speed"
  unset title
  set ylabel "delta_T [-]"
  plot csv every stride using "t_s":"delta_T_cmd" with lines lw 1 lc rgb "#999999" title "commanded", \
       "" every stride using "t_s":"delta_T" with lines lw 2 lc rgb "#1f77b4" title "actual"
  set ylabel "rotor speed [rpm]"
  plot csv every stride using "t_s":"rpm" with lines lw 2 lc rgb "#ff7f0e" title "rpm"
  unset multiplot

  set output out . "_cross_track." . f
  set title title . " - cross-track error (distance to the closest path point)"
  set ylabel "cross-track error [m]"
  if (two) {
    plot csv every stride using "t_s":"cross_track_m" with lines lw 2 lc rgb "#1f77b4" title label1, \
         csv2 every stride using "t_s":"cross_track_m" with lines lw 2 lc rgb "#d62728" title label2
  } else {
    plot csv every stride using "t_s":"cross_track_m" with lines lw 2 lc rgb "#1f77b4" title label1
  }
  unset output
}
