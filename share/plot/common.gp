# Shared layout of the qpath plots (loaded by path.gp, check.gp, sim.gp, trajectory.gp and
# envelope.gp). Every
# plot is laid out in pixels: the canvas is W x H, the plot area keeps fixed margins (ML, MR, MT,
# MB), so the panels of one image share their x axis positions and legends sit outside the data.
set datafile separator ","
set grid
max(a, b) = (a > b) ? a : b
min(a, b) = (a < b) ? a : b
# A round tic step (1, 2 or 5 times a power of ten) near x.
nice_step(x) = (e = 10**floor(log10(x)), m = x / e, e * ((m < 1.5) ? 1 : (m < 3.5) ? 2 : (m < 7.5) ? 5 : 10))

# `eval term(f)`: the terminal for format f ("png" or "svg") at the canvas size W x H.
term(f) = ((f eq "png") ? "set terminal pngcairo" : "set terminal svg background rgb 'white'") . \
          sprintf(" size %d,%d font ',11' noenhanced", W, H)

# `eval margins(l, r, t, b)`: plot area margins in pixels of the W x H canvas.
margins(l, r, t, b) = sprintf("set lmargin at screen %.5f; set rmargin at screen %.5f; " . \
                              "set tmargin at screen %.5f; set bmargin at screen %.5f", \
                              1.0 * l / W, 1 - 1.0 * r / W, 1 - 1.0 * t / H, 1.0 * b / H)

# `eval panel(i, n)`: panel i (1 = top) of n stacked between MT and MB with GAP pixels between
# them, all with the same left and right margins; only the bottom one labels its x axis.
GAP = 20
panel_h(n) = (H - MT - MB - (n - 1) * GAP) / (1.0 * n)
panel(i, n) = margins(ML, MR, MT + (i - 1) * (panel_h(n) + GAP), H - MT - i * panel_h(n) - (i - 1) * GAP) . \
              ((i < n) ? "; set format x ''; unset xlabel" : "; set format x '% h'; set xlabel XLABEL")

# `eval key_right(i, n)`: the legend of panel i of n (n = 1: the only plot) in the right margin.
key_right(i, n) = sprintf("set key at screen %.5f, screen %.5f left top Left reverse vertical " . \
                          "nobox samplen 3 spacing 1.1", \
                          1 - (MR - 12.0) / W, 1 - (1.0 * MT + (i - 1) * (panel_h(n) + GAP)) / H)

# map_fit(FLAT): a map (top or side view) of the data range [A0:A1] (horizontal) x [B0:B1]
# (vertical) in metres at one scale, filling its canvas. Pads the ranges (5 % of the larger span
# + 1 m) and keeps the aspect (height / width) within [AMIN:AMAX] by widening the short axis, but
# stretches the vertical scale of data flatter than FLAT instead (EXAGGERATION > 1); makes the
# plot area PW x PH pixels, at most PWMAX x PHMAX, with margins wide enough for a title WMIN
# wide centred over it. Sets A0, A1, B0, B1, PW, PH, ML, MR, W and H.
AMIN = 0.4
AMAX = 2.5
PWMAX = 800.0
PHMAX = 680.0
title_width(text) = 8 * strlen(text) + 40  # about, in pixels, at the 11 pt font
map_fit(FLAT) = ( \
  pad = 0.05 * max(A1 - A0, B1 - B0) + 1, A0 = A0 - pad, A1 = A1 + pad, B0 = B0 - pad, B1 = B1 + pad, \
  aspect = (B1 - B0) / (A1 - A0), EXAGGERATION = 1, \
  (aspect > AMAX) ? (span = (B1 - B0) / AMAX, A0 = (A0 + A1 - span) / 2, A1 = A0 + span) : \
  (aspect < FLAT) ? (EXAGGERATION = AMIN / aspect) : \
  (aspect < AMIN) ? (span = (A1 - A0) * AMIN, B0 = (B0 + B1 - span) / 2, B1 = B0 + span) : 0, \
  aspect = min(AMAX, max(AMIN, aspect)), \
  PW = (aspect * PWMAX > PHMAX) ? PHMAX / aspect : PWMAX, PH = PW * aspect, \
  ML = max(ML, (WMIN - PW) / 2), MR = max(MR, (WMIN - PW) / 2), \
  W = int(ML + PW + MR), H = int(MT + PH + MB), 0)

# `eval map_ranges`: the ranges map_fit chose, with the colorbox (if any) in the right margin
# and the legend above it, right of the top of the plot area.
map_ranges = "set xrange [A0:A1]; set yrange [B0:B1]; eval margins(ML, MR, MT, MB); " . \
             "set colorbox user origin screen (ML + PW + 16) / W, screen 1.0 * MB / H " . \
             "size screen 20.0 / W, screen (PH - 70) / H; eval key_right(1, 1)"

# The side view from the east (north right, altitude -z up) of path.gp and sim.gp, of the data
# range [A0:A1] (north) x [B0:B1] (altitude):
#   WMIN = side_wmin(HEADING); dummy = side_fit(0); eval term(f); eval map_ranges; eval side_view
#   set title side_title(HEADING)
# side_fit: a flat path gets at least 10 % of the horizontal extent (and 4 m) of altitude, and,
# flatter than 1:4, a stretched altitude scale (map_fit's EXAGGERATION, which the title states);
# side_view: the axis labels and the scale (one scale in both axes unless stretched).
SIDE_STRETCHED = 1.05
side_wmin(heading) = title_width(heading . " (altitude stretched 2.0x)")
side_fit(dummy) = (span = max(0.1 * (A1 - A0), 4), \
  (B1 - B0 < span) ? (B0 = (B0 + B1 - span) / 2, B1 = B0 + span) : 0, map_fit(0.25))
side_title(heading) = heading . \
  ((EXAGGERATION > SIDE_STRETCHED) ? sprintf(" (altitude stretched %.1fx)", EXAGGERATION) : "")
side_view = "set xlabel 'north x [m]'; set ylabel 'altitude -z [m]'; " . \
            "if (EXAGGERATION > SIDE_STRETCHED) { set size noratio } else { set size ratio -1 }"
