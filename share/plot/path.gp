# Plots of a path CSV from pathc (columns: README, "Path CSV").
#   gnuplot -e "csv='path.csv'; out='plots/path'" share/plot/path.gp
# writes out_3d, out_top, out_side and out_curvature, each as .png and .svg. Views are of the NED
# path as a pilot sees it: top view east right / north up, side view with altitude (-z) up.
# The path is coloured by curvature |k| [1/m]; circles mark the starts of commands.
if (!exists("csv") || !exists("out")) {
  print "usage: gnuplot -e \"csv='path.csv'; out='prefix'\" path.gp"
  exit status 2
}
if (!exists("title")) title = csv

set datafile separator ","
set palette defined (0 "#313695", 1 "#4575b4", 2 "#74add1", 3 "#fdae61", 4 "#f46d43", 5 "#a50026")
set cblabel "curvature |k| [1/m]"
set grid
set key top left opaque box

kappa = 'sqrt(column("k1_1pm")**2 + column("k2_1pm")**2)'
stats csv using (@kappa) nooutput
# Draw at most about 4000 points per curve: plenty for the eye, and fast for long paths.
stride = int(STATS_records / 4000) + 1
set cbrange [0:(STATS_max > 0 ? STATS_max : 1)]
stats csv using (-column("z_m")) nooutput
altitude_min = STATS_min
altitude_max = STATS_max
altitude_span = STATS_max - STATS_min
previous = -1
starts(c) = (c != previous) ? (previous = c, 1) : 0
first(x) = (starts(column("command")) ? x : NaN)

formats = "png svg"
do for [f in formats] {
  if (f eq "png") { set terminal pngcairo size 1000,800 font ",11" noenhanced }
  if (f eq "svg") { set terminal svg size 1000,800 font ",11" noenhanced }

  set output out . "_top." . f
  set title title . " - top view"
  set xlabel "east y [m]"
  set ylabel "north x [m]"
  set size ratio -1
  previous = -1
  plot csv every stride using "y_m":"x_m":(@kappa) with lines lw 3 lc palette title "path", \
       "" every stride using (first(column("y_m"))):"x_m" with points pt 6 ps 1.5 lc rgb "black" title "command start"

  set output out . "_side." . f
  set title title . " - side view from the east"
  set xlabel "north x [m]"
  set ylabel "altitude -z [m]"
  if (altitude_span < 2.0) {  # a flat path: show a few metres around it, not at true scale
    set size noratio
    set yrange [altitude_min - 5:altitude_max + 5]
  }
  previous = -1
  plot csv every stride using "x_m":(-column("z_m")):(@kappa) with lines lw 3 lc palette title "path", \
       "" every stride using (first(column("x_m"))):(-column("z_m")) with points pt 6 ps 1.5 lc rgb "black" title "command start"

  set yrange [*:*]
  set output out . "_3d." . f
  set title title . " - 3D"
  set xlabel "east y [m]"
  set ylabel "north x [m]"
  set zlabel "altitude -z [m]" rotate parallel
  set view 60, 30
  set view equal xyz
  if (altitude_span < 2.0) { set zrange [altitude_min - 5:altitude_max + 5] }
  set ticslevel 0
  previous = -1
  splot csv every stride using "y_m":"x_m":(-column("z_m")):(@kappa) with lines lw 3 lc palette title "path", \
        "" every stride using (first(column("y_m"))):"x_m":(-column("z_m")) with points pt 6 ps 1.5 lc rgb "black" title "command start"
  set view noequal
  set size noratio
  set zrange [*:*]

  set output out . "_curvature." . f
  set xlabel "arclength l [m]"
  set multiplot layout 3,1 title title . " - curvature and its derivatives over arclength"
  unset title
  set ylabel "k [1/m]"
  unset colorbox
  plot csv every stride using "l_m":"k1_1pm" with lines lw 2 title "k1", "" every stride using "l_m":"k2_1pm" with lines lw 2 title "k2", \
       "" every stride using "l_m":(@kappa) with lines lw 1 dt 2 lc rgb "black" title "|k|"
  set ylabel "k' [1/m^2]"
  plot csv every stride using "l_m":"dk1_1pm2" with lines lw 2 title "k1'", "" every stride using "l_m":"dk2_1pm2" with lines lw 2 title "k2'"
  set ylabel "k'' [1/m^3]"
  plot csv every stride using "l_m":"ddk1_1pm3" with lines lw 2 title "k1''", "" every stride using "l_m":"ddk2_1pm3" with lines lw 2 title "k2''"
  unset multiplot
  set colorbox
  unset output
}
