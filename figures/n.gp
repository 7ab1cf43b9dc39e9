# Figure "n" (paper appendix Fig. 5): MicaRL with n = 10, 20, 50 new units per iteration, at each
# environment's best eta: its training reward (top) and its loss, the Bellman residual of the last
# epoch (bottom, the quantity the paper's appendix discusses); mean over five seeds, shaded +-1 std
# (or, with band="ci", the t interval of the mean: common.gp). One key for all the panels at the
# top; a curve not drawn from all the seeds is listed at the figure's foot. Where
# curves coincide (all n at -200 on MountainCar) each stays visible: the first n of figure_n is
# drawn widest and first, each next one narrower over it, every second one dashed, and each n
# carries a few filled markers of its own shape, at rows of its own (no two n's markers at one row),
# drawn over all the lines.
load "figures/common.gp"
config(k, i) = "micarl-".word(envs, k)."-n".word(figure_n, i)."-eta".word(best_eta, k)
# The curves not drawn from all the seeds, listed at the figure's foot (common.gp).
do for [k = 1:words(envs)] { do for [i = 1:words(figure_n)] {
  notes = notes.note(short_env(word(envs, k))." n = ".word(figure_n, i), config(k, i))
} }
fig_w = 1800; fig_h = 1336 + int(note_lines(0) * note_line * fig_w / pdf_width)
eval terminal("n", fig_w, fig_h, png_points(fig_w))
# Inches: the frames' left edge, the gaps between frames, the right margin, the first frame's
# top, a frame's height (its width fills the rest).
left = 0.58; gap_x = 0.5; right = 0.2; top = 1.0; height = 1.45; gap_y = 0.56
columns = words(envs)
width = (pdf_width - left - right - (columns - 1) * gap_x) / columns
nn = words(figure_n)
width_of(i) = nn > 1 ? 3.2 - 2.2 * (i - 1) / (nn - 1.0) : 2
dash_of(i) = i % 2 == 0 ? 2 : 1
# The i-th n's markers: a filled square, triangle, circle, diamond, ... every marker_every rows,
# from row marker_from(i) on (five rows from one n's to the next's).
point_of(i) = word("5 9 7 13 11 15", (i - 1) % 6 + 1) + 0
marker_every = 5 * (nn > 1 ? nn : 2)
marker_from(i) = int((i - 0.5) * marker_every / nn)
etas = ""
do for [k = 1:words(envs)] { etas = etas.(k > 1 ? ", " : "").short_env(word(envs, k))." ".word(best_eta, k) }
set multiplot title "mean over seeds; ".band_words.log_band_words."\nMicaRL at each environment's best η: ".etas. \
                    "\nreward: its training reward; loss: its Bellman residual of the last epoch"
unset key
unset xlabel
unset ylabel
set label 1 "environment steps (millions)" at screen at_x(left + (pdf_width - left - right) / 2), at_y(top + 2 * height + gap_y + 0.3) center
eval foot_notes(top + 2 * height + gap_y + 0.42)
do for [row = 1:2] {
do for [k = 1:words(envs)] {
  env = word(envs, k)
  set title short_env(env).": ".(row == 1 ? "reward" : "loss")
  if (k == 1) {
    set label 4 (row == 1 ? "return" : "loss (log scale)") at screen at_x(0.1), at_y(top + (row - 1) * (height + gap_y) + height / 2) center rotate by 90
  } else {
    unset label 4
  }
  eval panel(left + (k - 1) * (width + gap_x), top + (row - 1) * (height + gap_y), width, height)
  # (no x tick label at the right end where the next panel's y tick labels stand beside it: common.gp)
  if (k < columns) { eval xtics_open_right } else { eval xtics_all }
  # The range of the stored curves (none stored: a fixed range, so that the empty panel still draws).
  eval y_reset
  if (row == 1) {
    do for [i = 1:nn] {
      eval y_add(mean(config(k, i)), 'lo_or_mid(micarl_reward)'); eval y_add(mean(config(k, i)), 'hi_or_mid(micarl_reward)')
    }
    eval y_linear(5)
    plot for [i = 1:nn] mean(config(k, i)) using (million_steps(0)):(lo(micarl_reward)):(hi(micarl_reward)) \
           with filledcurves lc rgb value("color_n".word(figure_n, i)) notitle, \
         for [i = 1:nn] mean(config(k, i)) using (million_steps(0)):(mid(micarl_reward)) \
           with lines lw width_of(i) dt dash_of(i) lc rgb value("color_n".word(figure_n, i)) notitle, \
         for [i = 1:nn] mean(config(k, i)) every marker_every::marker_from(i) using (million_steps(0)):(mid(micarl_reward)) \
           with points pt point_of(i) ps 0.5 lc rgb value("color_n".word(figure_n, i)) notitle
  } else {
    do for [i = 1:nn] {
      eval y_add(mean(config(k, i)), 'positive(lo_log_or_mid("loss"))'); eval y_add(mean(config(k, i)), 'positive(hi_or_mid("loss"))')
    }
    eval y_log(5)
    plot for [i = 1:nn] mean(config(k, i)) using (million_steps(0)):(lo_log("loss")):(hi("loss")) \
           with filledcurves lc rgb value("color_n".word(figure_n, i)) notitle, \
         for [i = 1:nn] mean(config(k, i)) using (million_steps(0)):(mid("loss")) \
           with lines lw width_of(i) dt dash_of(i) lc rgb value("color_n".word(figure_n, i)) notitle, \
         for [i = 1:nn] mean(config(k, i)) every marker_every::marker_from(i) using (million_steps(0)):(mid("loss")) \
           with points pt point_of(i) ps 0.5 lc rgb value("color_n".word(figure_n, i)) notitle
  }
  unset label 1; unset label 99
}
}
eval key_strip(0.565, 0.15)
set key width 0
plot for [i = 1:nn] NaN with linespoints lw width_of(i) dt dash_of(i) pt point_of(i) ps 0.5 lc rgb value("color_n".word(figure_n, i)) title "n = ".word(figure_n, i)
unset multiplot
