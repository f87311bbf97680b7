# The flight envelope of a sweep (pathsim --sweep ... --envelope FILE, or --plot DIR): the maximum
# cross-track error against the commanded speed, with and without pseudo control hedging. Each
# line is the median over the other swept values (turbulence seeds, gusts, winds), the band
# reaches up to the 95th percentile; the dashed vertical line is the design velocity v_max
# (pathcheck --vmax) and the dotted horizontal one 0.5 m. Log scale: without PCH the error grows
# by orders of magnitude past v_max.
#   gnuplot -e "csv='envelope.csv'; out='plots/race_track_envelope'; title='race track'" envelope.gp
# (or qpath-plot envelope ENVELOPE.csv PREFIX) writes out.png and out.svg.
if (!exists("csv") || !exists("out")) {
  print "usage: gnuplot -e \"csv='envelope.csv'; out='prefix'\" envelope.gp"
  exit status 2
}
if (!exists("title")) title = csv
dir = ""
do for [i = strlen(ARG0):1:-1] { if (ARG0[i:i] eq "/") { dir = ARG0[1:i]; break } }
load dir . "common.gp"
stats csv using "vmax_mps" nooutput
vmax = STATS_max
stats csv using "p95_cross_track_m" nooutput
top = STATS_max
stats csv using "median_cross_track_m" nooutput
bottom = STATS_min
stats csv using "speed_mps" nooutput
# The v_max label beside its line, on the side with more room: left of a line in the right
# third of the speeds, where it would run out of the plot into the legend.
vmax_label_right = (vmax > STATS_min + 2.0 / 3 * (STATS_max - STATS_min))
W = 1060; H = 620; ML = 90; MR = 280; MT = 45; MB = 60
# The rows of one PCH setting (the others are NaN, which gnuplot leaves out).
on(c) = (strcol("pch") eq "on") ? column(c) : NaN
off(c) = (strcol("pch") eq "off") ? column(c) : NaN
do for [f in "png svg"] {
  eval term(f)
  set output out . "." . f
  set title title . " - max cross-track error against commanded speed"
  eval margins(ML, MR, MT, MB); eval key_right(1, 1)
  set xlabel "commanded speed [m/s]"
  set ylabel "max cross-track error [m]"
  set logscale y
  set yrange [min(0.5, bottom) / 2 : max(1, top) * 2]
  # One speed swept: a metre per second either side (gnuplot warned of an empty x range and
  # drew the 0.5 m line over part of the axis). An explicit range does not hide a v_max beyond
  # it, as the autoscaled one does: it is then left out (it was drawn into the legend).
  show_vmax = 1
  if (STATS_max == STATS_min) {
    set xrange [STATS_min - 1 : STATS_max + 1]
    show_vmax = (vmax >= STATS_min - 1 && vmax <= STATS_max + 1)
  }
  set style fill transparent solid 0.25 noborder
  if (show_vmax) {
    set arrow 1 from vmax, graph 0 to vmax, graph 1 nohead dt 2 lw 2 lc rgb "black"
    if (vmax_label_right) {
      set label 1 sprintf("v_max %.2f m/s ", vmax) at vmax, graph 0.95 right front
    } else {
      set label 1 sprintf(" v_max %.2f m/s", vmax) at vmax, graph 0.95 left front
    }
  }
  plot csv using "speed_mps":(on("median_cross_track_m")):(on("p95_cross_track_m")) \
           with filledcurves lc rgb "#1f77b4" title "PCH: median to 95 %", \
       "" using "speed_mps":(on("median_cross_track_m")) with linespoints lw 2 pt 7 ps 0.7 \
           lc rgb "#1f77b4" title "PCH, median", \
       "" using "speed_mps":(off("median_cross_track_m")):(off("p95_cross_track_m")) \
           with filledcurves lc rgb "#d62728" title "no PCH: median to 95 %", \
       "" using "speed_mps":(off("median_cross_track_m")) with linespoints lw 2 pt 5 ps 0.7 \
           lc rgb "#d62728" title "no PCH, median", \
       0.5 with lines dt 3 lw 1.5 lc rgb "gray30" title "0.5 m"
  unset arrow 1; unset label 1
}
