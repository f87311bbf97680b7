# Plots of pathcheck's per-sample requirements CSV (pathcheck -o): how much of each vehicle limit
# the path uses along its arclength, and the raw requirements.
#   gnuplot -e "csv='req.csv'; out='plots/check'; title='race track at 9 m/s'" share/plot/check.gp
# writes out_usage and out_requirements (.png and .svg).
# Usage is the fraction of a limit: above 1 the limit is broken. For the upper limits it is
# 1 - margin (delta_T / delta_T_max, |tilt rate| / limit, |thrust rate| / limit); for the minimum
# thrust it is delta_T_min / delta_T = 1 / (1 + margin).
if (!exists("csv") || !exists("out")) {
  print "usage: gnuplot -e \"csv='requirements.csv'; out='prefix'\" check.gp"
  exit status 2
}
if (!exists("title")) title = csv
dir = ""
do for [i = strlen(ARG0):1:-1] { if (ARG0[i:i] eq "/") { dir = ARG0[1:i]; break } }
load dir . "common.gp"
stats csv using "l_m" nooutput
stride = int(STATS_records / 4000) + 1
set xrange [0:STATS_max]
# Both images share one layout, so their arclength axes line up too; legends are on the right.
W = 1100; ML = 90; MR = 230; MT = 45; MB = 60
XLABEL = "arclength l [m]"

do for [f in "png svg"] {
  H = 650
  eval term(f)
  set output out . "_usage." . f
  set title title . " - use of the vehicle limits along the path"
  eval panel(1, 1); eval key_right(1, 1)
  set ylabel "fraction of the limit [-]"
  set yrange [0:1.1<*]  # the limit, 1, is never on the border
  plot csv every stride using "l_m":(1 - column("margin_thrust_max")) with lines lw 2 title "thrust / max thrust", \
       "" every stride using "l_m":(1 / (1 + column("margin_thrust_min"))) with lines lw 2 title "min thrust / thrust", \
       "" every stride using "l_m":(1 - column("margin_tilt_rate")) with lines lw 2 title "tilt rate / limit", \
       "" every stride using "l_m":(1 - column("margin_thrust_rate")) with lines lw 2 title "thrust rate / limit", \
       1 with lines lw 2 dt 2 lc rgb "red" title "limit"
  set yrange [*:*]

  H = 850
  eval term(f)
  set output out . "_requirements." . f
  set offsets 0, 0, graph 0.08, graph 0.08
  set multiplot title title . " - what the path asks of the vehicle"
  unset title
  eval panel(1, 3); eval key_right(1, 3)
  set ylabel "delta_T [-]"
  plot csv every stride using "l_m":"delta_T" with lines lw 2 title "normalized thrust"
  eval panel(2, 3); eval key_right(2, 3)
  set ylabel "tilt rate [rad/s]"
  plot csv every stride using "l_m":"tilt_rate_radps" with lines lw 2 title "sqrt(p^2 + q^2)"
  eval panel(3, 3); eval key_right(3, 3)
  set ylabel "d delta_T/dt [1/s]"
  plot csv every stride using "l_m":"thrust_rate_1ps" with lines lw 2 title "thrust rate"
  unset multiplot
  set offsets 0, 0, 0, 0
  unset output
}
