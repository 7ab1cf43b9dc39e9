# Figure "zoom" (paper Fig. 3): reward curves near their final values on CartPole-v1,
# Acrobot-v1 and Pendulum-v1; MicaRL (training reward) vs DQN and A2C (evaluation reward);
# mean over five seeds, shaded +-1 standard deviation (or, with band="ci", the t interval
# of the mean: common.gp). One key for the three panels at the top; each panel's title names
# MicaRL's setting there; a curve not drawn from all the seeds is listed at the figure's foot.
load "figures/common.gp"
# The curves not drawn from all the seeds, listed at the figure's foot (common.gp).
do for [k = 1:words(zoom_envs)] {
  env = word(zoom_envs, k)
  notes = notes.note(short_env(env)." MicaRL", "micarl-".env."-".word(zoom_bests, k)).note(short_env(env)." DQN", "dqn-".env).note(short_env(env)." A2C", "a2c-".env)
}
fig_w = 1500; fig_h = 585 + int(note_lines(0) * note_line * fig_w / pdf_width)
eval terminal("zoom", fig_w, fig_h, png_points(fig_w))
panels = words(zoom_envs)
# Inches: the frames' left edge, the gap between two frames, the right margin; top and height.
left = 0.58; gap = 0.5; right = 0.2; top = 0.7; height = 1.42
width = (pdf_width - left - right - (panels - 1) * gap) / panels
set multiplot title "mean over seeds; ".band_words
unset ylabel
set label 4 "return" at screen at_x(0.12), at_y(top + height / 2) center rotate by 90
unset xlabel
set label 1 "environment steps (millions)" at screen at_x(left + (pdf_width - left - right) / 2), at_y(top + height + 0.3) center
eval foot_notes(top + height + 0.42)
unset key
do for [k = 1:panels] {
  env = word(zoom_envs, k)
  m = "micarl-".env."-".word(zoom_bests, k)
  set title short_env(env).": MicaRL ".word(zoom_bests, k)
  eval panel(left + (k - 1) * (width + gap), top, width, height)
  set yrange [word(zoom_ylow, k):word(zoom_yhigh, k)]
  set ytics nice_step(word(zoom_yhigh, k) - word(zoom_ylow, k), 5)
  plot mean(m) using (million_steps(0)):(lo(micarl_reward)):(hi(micarl_reward)) with filledcurves lc rgb color_micarl notitle, \
       mean("dqn-".env) using (million_steps(0)):(lo(baseline_reward)):(hi(baseline_reward)) with filledcurves lc rgb color_dqn notitle, \
       mean("a2c-".env) using (million_steps(0)):(lo(baseline_reward)):(hi(baseline_reward)) with filledcurves lc rgb color_a2c notitle, \
       mean(m) using (million_steps(0)):(mid(micarl_reward)) with lines ls 1 notitle, \
       mean("dqn-".env) using (million_steps(0)):(mid(baseline_reward)) with lines ls 2 notitle, \
       mean("a2c-".env) using (million_steps(0)):(mid(baseline_reward)) with lines ls 3 notitle
  unset label 1
  unset label 4
  unset label 99
}
eval key_strip(0.255, 0.15)
plot NaN with lines ls 1 title "MicaRL (training reward)", \
     NaN with lines ls 2 title "DQN (evaluation reward)", \
     NaN with lines ls 3 title "A2C (evaluation reward)"
unset multiplot
