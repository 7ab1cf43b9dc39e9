# Figure "long" (beyond the paper): the longer runs, 3M steps (300 iterations) with the fixed
# fan-in the registry's rule picked, beside the paper's 1M-step full cascade of the same setting.
# A row per longer run (the registry's long_runs, CONFIG:SUFFIX: CONFIG the paper's run, CONFIG-SUFFIX
# the longer one), its name above it: its training reward (left) and its loss, the Bellman
# residual of the last epoch (right, log scale); mean over the stored seeds, shaded +-1 std (or,
# with band="ci", the t interval of the mean: common.gp) where at least two seeds are stored (a
# curve of one seed has no band, and its key says so). The dotted line marks the paper's 1M steps.
# Each row's key, above its panels, names both curves; a curve not stored yet keeps its entry,
# "(not run)", in its place in the key line.
load "figures/common.gp"
rows = words(long_pairs)
# A run's fan-in, from its own record of its settings (seed 1's).
fan_in_of(config) = system("awk -F= '$1 == \"fan-in\" { print $2; exit }' results/runs/".config."/seed1.settings 2>/dev/null")
fan_words(config) = fan_in_of(config) eq "" ? "a fixed fan-in" : "--fan-in ".fan_in_of(config)
# Inches: the frames' left edge, the gap between the two columns, the right margin; the header's
# room; per row the room above its frames (its name and its key) and below them (tick labels and a
# gap); a frame's height, from the rows to fill at most 8.45 inches (1.6 at most).
left = 0.7; gap_x = 0.78; right = 0.12; header = 0.45; above = 0.4; below = 0.3
panel_rows = rows > 0 ? rows : 1
height = (8.45 - header - 0.42 + below) / panel_rows - above - below
height = height < 1.6 ? height : 1.6
figure_in = header + panel_rows * (above + height + below) + 0.42 - below
fig_w = 1500; fig_h = int(fig_w * figure_in / pdf_width + 0.5)
eval terminal("long", fig_w, fig_h, png_points(fig_w))
width = (pdf_width - left - right - gap_x) / 2
color_long = "#d62728"
# The two curves: the paper's run widest and first, the longer one narrower and dashed over it, so
# that both stay visible where they coincide (MountainCar's -200).
set style line 11 lw 3.2 lc rgb color_micarl
set style line 12 lw 1.2 dt (6, 3) lc rgb color_long
set xrange [0:3]
set xtics 0.5
unset xlabel
unset ylabel
unset key
set arrow 1 from 1, graph 0 to 1, graph 1 nohead dt 3 lc rgb "#555555" back
if (rows == 0) {
  # No longer run in the registry yet: one empty panel that says so.
  set multiplot title "the longer runs: none in the registry yet (configs/experiments.mk, long_runs)"
  eval panel(left, header + above, pdf_width - left - right, height)
  set yrange [0:1]
  plot NaN notitle
  unset multiplot
  exit
}
set multiplot title "3M steps with a fixed fan-in against the paper's 1M-step full cascade; mean over the stored seeds\n". \
                    band_words." where at least two are stored".log_band_words
set label 2 "environment steps (millions)" at screen at_x(pdf_width / 2), at_y(figure_in - 0.12) center
do for [r = 1:rows] {
  pair = word(long_pairs, r)
  paper = config_of(pair)
  longer = variant_of(pair)
  row_top = header + (r - 1) * (above + height + below)
  frame_top = row_top + above
  # The row's name and key (drawn with its left panel).
  set label 3 longer at screen at_x(pdf_width / 2), at_y(row_top + 0.08) center
  eval key_entry(10, left, row_top + 0.23, seeds_of(paper) > 0 ? "1M, full cascade".band_note(paper) : "1M, full cascade (not run)", 11)
  eval key_entry(11, left + width + 0.15, row_top + 0.23, \
                 seeds_of(longer) > 0 ? "3M, ".fan_words(longer).band_note(longer) : "3M, fixed fan-in (not run)", 12)
  do for [column = 1:2] {
    # The y axis's name, beside the frame.
    set label 4 (column == 1 ? "return" : "loss (log)") at screen at_x(left + (column - 1) * (width + gap_x) - 0.58), at_y(frame_top + height / 2) center rotate by 90
    eval panel(left + (column - 1) * (width + gap_x), frame_top, width, height)
    eval y_reset
    if (column == 1) {
      eval y_add(mean(paper), 'lo_or_mid(micarl_reward)'); eval y_add(mean(paper), 'hi_or_mid(micarl_reward)')
      eval y_add(mean(longer), 'lo_or_mid(micarl_reward)'); eval y_add(mean(longer), 'hi_or_mid(micarl_reward)')
      eval y_linear(4)
      plot mean(paper) using (million_steps(0)):(lo(micarl_reward)):(hi(micarl_reward)) with filledcurves lc rgb color_micarl notitle, \
           mean(longer) using (million_steps(0)):(lo(micarl_reward)):(hi(micarl_reward)) with filledcurves lc rgb color_long notitle, \
           mean(paper) using (million_steps(0)):(mid(micarl_reward)) with lines ls 11 notitle, \
           mean(longer) using (million_steps(0)):(mid(micarl_reward)) with lines ls 12 notitle
    } else {
      eval y_add(mean(paper), 'positive(lo_log_or_mid("loss"))'); eval y_add(mean(paper), 'positive(hi_or_mid("loss"))')
      eval y_add(mean(longer), 'positive(lo_log_or_mid("loss"))'); eval y_add(mean(longer), 'positive(hi_or_mid("loss"))')
      eval y_log(4)
      plot mean(paper) using (million_steps(0)):(lo_log("loss")):(hi("loss")) with filledcurves lc rgb color_micarl notitle, \
           mean(longer) using (million_steps(0)):(lo_log("loss")):(hi("loss")) with filledcurves lc rgb color_long notitle, \
           mean(paper) using (million_steps(0)):(mid("loss")) with lines ls 11 notitle, \
           mean(longer) using (million_steps(0)):(mid("loss")) with lines ls 12 notitle
    }
    unset label 2; unset label 3
    eval unset_entry(10); eval unset_entry(11)
  }
}
unset multiplot
