# Figure "long" (beyond the paper): the longer runs, 3M steps (300 iterations) with the fixed
# fan-in the registry's rule picked, beside the paper's 1M-step full cascade of the same setting.
# A row per longer run (the registry's long_runs, CONFIG:SUFFIX: CONFIG the paper's run, CONFIG-SUFFIX
# the longer one): its training reward (left) and its loss, the Bellman residual of the last epoch
# (right, log scale); mean over the stored seeds, shaded +-1 std (or, with band="ci", the t interval
# of the mean: common.gp). The dotted line marks the paper's 1M steps.
load "figures/common.gp"
rows = words(long_pairs)
# A run's fan-in, from its own record of its settings (seed 1's).
fan_in_of(config) = system("awk -F= '$1 == \"fan-in\" { print $2; exit }' results/runs/".config."/seed1.settings 2>/dev/null")
fan_words(config) = fan_in_of(config) eq "" ? "a fixed fan-in" : "--fan-in ".fan_in_of(config)
eval terminal("long", 1500, 380 * (rows > 0 ? rows : 1) + 80, 10)
color_long = "#d62728"
set xrange [0:3]
set xtics 0.5
set arrow 1 from 1, graph 0 to 1, graph 1 nohead dt 3 lc rgb "#555555" back
if (rows == 0) {
  # No longer run in the registry yet: one empty panel that says so.
  set multiplot layout 1,1 title "the longer runs: none in the registry yet (configs/experiments.mk, long_runs)"
  set yrange [0:1]
  plot NaN notitle
  unset multiplot
  exit
}
set multiplot layout rows,2 title "3M steps with a fixed fan-in against the paper's 1M-step full cascade; mean over seeds; ".band_words.log_band_words scale 1,0.97
do for [r = 1:rows] {
  pair = word(long_pairs, r)
  paper = config_of(pair)
  longer = variant_of(pair)
  do for [column = 1:2] {
    set title longer." - ".(column == 1 ? "reward" : "loss")
    stored = seeds_of(paper) + seeds_of(longer)
    if (column == 1) {
      unset logscale y
      set ylabel "return"
      if (stored == 0) { set yrange [0:1] } else { set yrange [*:*] }
      plot mean(paper) using (million_steps(0)):(lo(micarl_reward)):(hi(micarl_reward)) with filledcurves lc rgb color_micarl notitle, \
           mean(longer) using (million_steps(0)):(lo(micarl_reward)):(hi(micarl_reward)) with filledcurves lc rgb color_long notitle, \
           mean(paper) using (million_steps(0)):(mid(micarl_reward)) with lines lw 2.5 lc rgb color_micarl \
             title "1M steps, full cascade".seeds_note(paper), \
           mean(longer) using (million_steps(0)):(mid(micarl_reward)) with lines lw 1.5 lc rgb color_long \
             title "3M steps, ".fan_words(longer).seeds_note(longer), \
           NaN with lines lw 2 lc rgb color_micarl title not_run(paper, "1M steps, full cascade"), \
           NaN with lines lw 2 lc rgb color_long title not_run(longer, "3M steps, fixed fan-in")
    } else {
      set logscale y
      set ylabel "loss (log scale)"
      if (stored == 0) { set yrange [0.1:1] } else { set yrange [*:*] }
      plot mean(paper) using (million_steps(0)):(lo_log("loss")):(hi("loss")) with filledcurves lc rgb color_micarl notitle, \
           mean(longer) using (million_steps(0)):(lo_log("loss")):(hi("loss")) with filledcurves lc rgb color_long notitle, \
           mean(paper) using (million_steps(0)):(mid("loss")) with lines lw 2.5 lc rgb color_micarl \
             title "1M steps, full cascade".seeds_note(paper), \
           mean(longer) using (million_steps(0)):(mid("loss")) with lines lw 1.5 lc rgb color_long \
             title "3M steps, ".fan_words(longer).seeds_note(longer), \
           NaN with lines lw 2 lc rgb color_micarl title not_run(paper, "1M steps, full cascade"), \
           NaN with lines lw 2 lc rgb color_long title not_run(longer, "3M steps, fixed fan-in")
    }
  }
}
unset multiplot
