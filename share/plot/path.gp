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
dir = ""
do for [i = strlen(ARG0):1:-1] { if (ARG0[i:i] eq "/") { dir = ARG0[1:i]; break } }
load dir . "common.gp"

set palette defined (0 "#313695", 1 "#4575b4", 2 "#74add1", 3 "#fdae61", 4 "#f46d43", 5 "#a50026")
set cblabel "curvature |k| [1/m]"

kappa = 'sqrt(column("k1_1pm")**2 + column("k2_1pm")**2)'
stats csv using (@kappa) nooutput
# Draw at most about 4000 points per curve: plenty for the eye, and fast for long paths.
stride = int(STATS_records / 4000) + 1
set cbrange [0:(STATS_max > 0 ? STATS_max : 1)]
# A curvature panel whose curves are all zero (k' of a circle) gets [-1:1], not a warning.
zero_k = (STATS_max == 0)
stats csv using (abs(column("dk1_1pm2")) + abs(column("dk2_1pm2"))) nooutput
zero_dk = (STATS_max == 0)
stats csv using (abs(column("ddk1_1pm3")) + abs(column("ddk2_1pm3"))) nooutput
zero_ddk = (STATS_max == 0)
yrange_if_zero(zero) = zero ? "set yrange [-1:1]" : "set yrange [*:*]"
stats csv using "x_m":"y_m" nooutput
north_min = STATS_min_x; north_max = STATS_max_x; east_min = STATS_min_y; east_max = STATS_max_y
stats csv using "l_m":(-column("z_m")) nooutput
length = STATS_max_x; alt_min = STATS_min_y; alt_max = STATS_max_y
previous = -1
starts(c) = (c != previous) ? (previous = c, 1) : 0
first(x) = (starts(column("command")) ? x : NaN)
path_style = "with lines lw 3 lc palette title 'path'"
start_style = "with points pt 6 ps 1.5 lw 1.5 lc rgb 'black' title 'command start'"

do for [f in "png svg"] {
  # Top view at one scale: east right, north up.
  ML = 80; MR = 185; MT = 45; MB = 55
  A0 = east_min; A1 = east_max; B0 = north_min; B1 = north_max
  heading = title . " - top view"
  WMIN = title_width(heading)
  dummy = map_fit(0)
  eval term(f)
  eval map_ranges
  set output out . "_top." . f
  set title heading
  set xlabel "east y [m]"
  set ylabel "north x [m]"
  set size ratio -1
  previous = -1
  plot csv every stride using "y_m":"x_m":(@kappa) @path_style, \
       "" every stride using (first(column("y_m"))):"x_m" @start_style

  # Side view from the east: north right, altitude up (common.gp's side_fit).
  A0 = north_min; A1 = north_max; B0 = alt_min; B1 = alt_max
  ML = 80; MR = 185
  heading = title . " - side view from the east"
  WMIN = side_wmin(heading)
  dummy = side_fit(0)
  eval term(f)
  eval map_ranges
  eval side_view
  set output out . "_side." . f
  set title side_title(heading)
  previous = -1
  plot csv every stride using "x_m":(-column("z_m")):(@kappa) @path_style, \
       "" every stride using (first(column("x_m"))):(-column("z_m")) @start_style
  set size noratio
  set xrange [*:*]; set yrange [*:*]

  # 3D at one scale in all axes, in a box with a square base and at least a quarter as high
  # as wide, so that neither a flat path nor a straight line squashes an axis.
  W = 1000; H = 800
  eval term(f)
  set output out . "_3d." . f
  set lmargin; set rmargin; set tmargin; set bmargin
  set colorbox user origin screen 0.87, screen 0.3 size screen 0.025, screen 0.4
  set key at screen 0.02, screen 0.97 left top vertical box opaque samplen 2
  set title title . " - 3D" offset 0, -1
  set xlabel "east y [m]"
  set ylabel "north x [m]"
  set zlabel "altitude -z [m]" rotate parallel
  span = 1.1 * max(east_max - east_min, north_max - north_min) + 2
  set xrange [(east_min + east_max - span) / 2:(east_min + east_max + span) / 2]
  set yrange [(north_min + north_max - span) / 2:(north_min + north_max + span) / 2]
  zspan = min(span, max(0.25 * span, 1.1 * (alt_max - alt_min) + 2))
  set zrange [(alt_min + alt_max - zspan) / 2:(alt_min + alt_max + zspan) / 2]
  set ztics nice_step(zspan / 3)  # a short altitude axis gets few tics
  set view 60, 30, 1.25 - 0.25 * (zspan / span - 0.25) / 0.75  # larger for a flatter box
  set view equal xyz
  set border 4095 lc rgb "#888888"
  set tics textcolor rgb "black"
  set ticslevel 0
  previous = -1
  splot csv every stride using "y_m":"x_m":(-column("z_m")):(@kappa) @path_style, \
        "" every stride using (first(column("y_m"))):"x_m":(-column("z_m")) @start_style
  set view noequal
  set border 31 lc rgb "black"
  set ztics autofreq
  set xrange [*:*]; set yrange [*:*]; set zrange [*:*]
  set title offset 0, 0

  # Curvature and its derivatives: three panels over one arclength axis, legends on the right.
  W = 1100; H = 850; ML = 90; MR = 120; MT = 45; MB = 60
  eval term(f)
  set output out . "_curvature." . f
  XLABEL = "arclength l [m]"
  set xrange [0:length]
  set offsets 0, 0, graph 0.08, graph 0.08
  unset colorbox
  set multiplot title title . " - curvature and its derivatives over arclength"
  unset title
  eval panel(1, 3); eval key_right(1, 3); eval yrange_if_zero(zero_k)
  set ylabel "k [1/m]"
  plot csv every stride using "l_m":"k1_1pm" with lines lw 2 title "k1", "" every stride using "l_m":"k2_1pm" with lines lw 2 title "k2", \
       "" every stride using "l_m":(@kappa) with lines lw 1 dt 2 lc rgb "black" title "|k|"
  eval panel(2, 3); eval key_right(2, 3); eval yrange_if_zero(zero_dk)
  set ylabel "k' [1/m^2]"
  plot csv every stride using "l_m":"dk1_1pm2" with lines lw 2 title "k1'", "" every stride using "l_m":"dk2_1pm2" with lines lw 2 title "k2'"
  eval panel(3, 3); eval key_right(3, 3); eval yrange_if_zero(zero_ddk)
  set ylabel "k'' [1/m^3]"
  plot csv every stride using "l_m":"ddk1_1pm3" with lines lw 2 title "k1''", "" every stride using "l_m":"ddk2_1pm3" with lines lw 2 title "k2''"
  unset multiplot
  set offsets 0, 0, 0, 0
  set xrange [*:*]; set yrange [*:*]
  unset output
}
