# Plots of a pathsim log CSV: desired path against the flown track, speeds, thrust and rpm, and
# the cross-track error over time. With csv2 (a second log, e.g. pathsim --compare without PCH)
# both flights are drawn, labelled label1 and label2.
#   gnuplot -e "csv='flight.csv'; out='plots/flight'" share/plot/sim.gp
#   gnuplot -e "csv='pch.csv'; csv2='nopch.csv'; label1='PCH'; label2='no PCH'; out='plots/cmp'" sim.gp
# writes out_track (top view), out_side (side view from the east, as qpath-plot path's), out_speed,
# out_thrust and out_cross_track (.png and .svg).
if (!exists("csv") || !exists("out")) {
  print "usage: gnuplot -e \"csv='log.csv'; out='prefix'\" sim.gp"
  exit status 2
}
if (!exists("title")) title = csv
if (!exists("label1")) label1 = "flown"
if (!exists("label2")) label2 = "flown (2)"
two = exists("csv2")
if (!two) csv2 = csv  # never drawn (the "for [i = 1:two]" clauses are empty), but a file
dir = ""
do for [i = strlen(ARG0):1:-1] { if (ARG0[i:i] eq "/") { dir = ARG0[1:i]; break } }
load dir . "common.gp"
stats csv using "t_s" nooutput
stride = int(STATS_records / 4000) + 1
t_end = STATS_max
stats csv using "x_ref_m":"y_ref_m" nooutput
north_min = STATS_min_x; north_max = STATS_max_x; east_min = STATS_min_y; east_max = STATS_max_y
stats csv using "x_m":"y_m" nooutput
north_min = min(north_min, STATS_min_x); north_max = max(north_max, STATS_max_x)
east_min = min(east_min, STATS_min_y); east_max = max(east_max, STATS_max_y)
stats csv using (-column("z_ref_m")):(-column("z_m")) nooutput
alt_min = min(STATS_min_x, STATS_min_y); alt_max = max(STATS_max_x, STATS_max_y)
if (two) {
  stats csv2 using "t_s":"x_m" nooutput
  t_end = max(t_end, STATS_max_x); north_min = min(north_min, STATS_min_y); north_max = max(north_max, STATS_max_y)
  stats csv2 using "y_m":(-column("z_m")) nooutput
  east_min = min(east_min, STATS_min_x); east_max = max(east_max, STATS_max_x)
  alt_min = min(alt_min, STATS_min_y); alt_max = max(alt_max, STATS_max_y)
}
speed = 'sqrt(column("vx_mps")**2 + column("vy_mps")**2 + column("vz_mps")**2)'
c1 = "#1f77b4"; c2 = "#d62728"  # the first and the second flight in every plot
XLABEL = "time t [s]"

do for [f in "png svg"] {
  # Top view at one scale (east right, north up) filling the canvas; legend on the right.
  ML = 80; MR = 230; MT = 45; MB = 55
  A0 = east_min; A1 = east_max; B0 = north_min; B1 = north_max
  heading = title . " - desired path and flown track, top view"
  WMIN = title_width(heading)
  dummy = map_fit(0)
  eval term(f)
  eval map_ranges
  set output out . "_track." . f
  set title heading
  set xlabel "east y [m]"
  set ylabel "north x [m]"
  set size ratio -1
  plot csv every stride using "y_ref_m":"x_ref_m" with lines lw 4 lc rgb "#bbbbbb" title "reference on the path", \
       "" every stride using "y_m":"x_m" with lines lw 2 lc rgb c1 title label1, \
       for [i = 1:two] csv2 every stride using "y_m":"x_m" with lines lw 2 lc rgb c2 title label2

  # Side view from the east (north right, altitude up), laid out as qpath-plot path's: a loop
  # or a climb, a line in the top view, shows here.
  ML = 80; MR = 230
  A0 = north_min; A1 = north_max; B0 = alt_min; B1 = alt_max
  heading = title . " - desired path and flown track, side view from the east"
  WMIN = side_wmin(heading)
  dummy = side_fit(0)
  eval term(f)
  eval map_ranges
  eval side_view
  set output out . "_side." . f
  set title side_title(heading)
  plot csv every stride using "x_ref_m":(-column("z_ref_m")) with lines lw 4 lc rgb "#bbbbbb" title "reference on the path", \
       "" every stride using "x_m":(-column("z_m")) with lines lw 2 lc rgb c1 title label1, \
       for [i = 1:two] csv2 every stride using "x_m":(-column("z_m")) with lines lw 2 lc rgb c2 title label2
  set size noratio
  set xrange [0:t_end]; set yrange [*:*]

  # Time plots: one layout (so their time axes line up), legends in the right margin.
  W = 1100; ML = 90; MR = 250; MT = 45; MB = 60
  H = 650
  eval term(f)
  set output out . "_speed." . f
  set title title . " - commanded, reference and actual speed"
  eval panel(1, 1); eval key_right(1, 1)
  set ylabel "speed [m/s]"
  set yrange [0:*]
  set offsets 0, 0, graph 0.05, 0
  suffix1 = two ? " (" . label1 . ")" : ""
  plot csv every stride using "t_s":"speed_cmd_mps" with lines lw 2 dt 2 lc rgb "black" title "commanded", \
       "" every stride using "t_s":"ldot_mps" with lines lw 2 lc rgb "#2ca02c" title "reference l_dot" . suffix1, \
       "" every stride using "t_s":(@speed) with lines lw 2 lc rgb c1 title "actual |v|" . suffix1, \
       for [i = 1:two] csv2 every stride using "t_s":(@speed) with lines lw 2 lc rgb c2 title "actual |v| (" . label2 . ")"
  set yrange [*:*]

  # Thrust and rotor speed of each flight (the second dashed, so that both show where they
  # coincide); the commanded thrust thin and black over them.
  H = 800
  eval term(f)
  set output out . "_thrust." . f
  set offsets 0, 0, graph 0.06, graph 0.06  # saturated thrust (1) is not hidden in the border
  set multiplot title title . " - thrust and rotor speed"
  unset title
  eval panel(1, 2); eval key_right(1, 2)
  set ylabel "delta_T [-]"
  plot csv every stride using "t_s":"delta_T" with lines lw 3 lc rgb c1 title "actual" . suffix1, \
       for [i = 1:two] csv2 every stride using "t_s":"delta_T" with lines lw 2 dt (8, 4) lc rgb c2 title "actual (" . label2 . ")", \
       csv every stride using "t_s":"delta_T_cmd" with lines lw 1 lc rgb "black" title "commanded", \
       for [i = 1:two] csv2 every stride using "t_s":"delta_T_cmd" with lines lw 1 lc rgb "black" notitle
  eval panel(2, 2); eval key_right(2, 2)
  set ylabel "rotor speed [rpm]"
  plot csv every stride using "t_s":"rpm" with lines lw 3 lc rgb c1 title "rpm" . suffix1, \
       for [i = 1:two] csv2 every stride using "t_s":"rpm" with lines lw 2 dt (8, 4) lc rgb c2 title "rpm (" . label2 . ")"
  unset multiplot
  set offsets 0, 0, 0, 0

  H = 650
  eval term(f)
  set output out . "_cross_track." . f
  set title title . " - cross-track error (distance to the closest path point)"
  eval panel(1, 1); eval key_right(1, 1)
  set ylabel "cross-track error [m]"
  set yrange [0:*]
  set offsets 0, 0, graph 0.05, 0
  plot csv every stride using "t_s":"cross_track_m" with lines lw 2 lc rgb c1 title label1, \
       for [i = 1:two] csv2 every stride using "t_s":"cross_track_m" with lines lw 2 lc rgb c2 title label2
  set yrange [*:*]; set xrange [*:*]
  set offsets 0, 0, 0, 0
  unset output
}
