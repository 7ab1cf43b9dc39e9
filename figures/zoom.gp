# Figure "zoom" (paper Fig. 3): reward curves near their final values on CartPole-v1,
# Acrobot-v1 and Pendulum-v1; MicaRL (training reward) vs DQN and A2C (evaluation reward);
# mean over five seeds, shaded +-1 standard deviation (or, with band="ci", the t interval
# of the mean: common.gp). One key for the three panels at the top; each panel's title names
# MicaRL's setting there; a curve not drawn from all the seeds is listed at the figure's foot. Each
# panel's y range is the paper's (the registry's zoom_ylow, zoom_yhigh): a curve whose mean lies
# wholly outside it over the steps plotted is not seen there, and its key entry says so, naming
# the panel ("A2C (Pendulum: below this range)").
load "figures/common.gp"
# The curves not drawn from all the seeds, listed at the figure's foot (common.gp).
do for [k = 1:words(zoom_envs)] {
  env = word(zoom_envs, k)
  notes = notes.note(short_env(env)." MicaRL", "micarl-".env."-".word(zoom_bests, k)).note(short_env(env)." DQN", "dqn-".env).note(short_env(env)." A2C", "a2c-".env)
}
fig_w = 1500; fig_h = 615 + int(note_lines(0) * note_line * fig_w / pdf_width)
eval terminal("zoom", fig_w, fig_h, png_points(fig_w))
panels = words(zoom_envs)
# Inches: the frames' left edge, the gap between two frames, the right margin; top and height.
left = 0.58; gap = 0.5; right = 0.2; top = 0.83; height = 1.42
width = (pdf_width - left - right - (panels - 1) * gap) / panels
set multiplot title "mean over seeds; ".band_words."\nMicaRL's training reward, DQN's and A2C's evaluation reward"
# The curves of a panel (MicaRL, DQN, A2C): their names in the key, mean files and reward columns,
# and what the key says of the panels where one lies wholly outside the y range (from the loop).
algo_name(c) = word("MicaRL DQN A2C", c)
curve_file(c, env, m) = c == 1 ? mean(m) : c == 2 ? mean("dqn-".env) : mean("a2c-".env)
curve_reward(c) = c == 1 ? micarl_reward : baseline_reward
array outside[3]
do for [c = 1:3] { outside[c] = "" }
key_title(c) = algo_name(c).(outside[c] eq "" ? "" : " (".outside[c][3:].")")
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
  # (no x tick label at the right end where the next panel's y tick labels stand beside it: common.gp)
  if (k < panels) { eval xtics_open_right } else { eval xtics_all }
  set yrange [word(zoom_ylow, k):word(zoom_yhigh, k)]
  set ytics nice_step(word(zoom_yhigh, k) - word(zoom_ylow, k), 5)
  # Each curve's mean over the steps plotted, against the panel's y range.
  do for [c = 1:3] {
    file = curve_file(c, env, m)
    reward = curve_reward(c)
    undefine STATS_*
    if (system("test -f '".file."' && echo 1") eq "1") { stats [x_low:x_high][*:*] file using (million_steps(0)):(mid(reward)) nooutput }
    if (exists("STATS_max_y")) {
      if (STATS_max_y < word(zoom_ylow, k) + 0) { outside[c] = outside[c]."; ".short_env(env).": below this range" }
      if (STATS_min_y > word(zoom_yhigh, k) + 0) { outside[c] = outside[c]."; ".short_env(env).": above this range" }
    }
  }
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
# The key, drawn by hand (common.gp's key_entry: gnuplot would give each entry the longest one's
# width, and three of those do not fit in a line), centred, each entry as wide as its text
# (about 0.07 inches a character) and 0.3 inches from the next.
eval key_strip(0.385, 0.15)
unset key
key_width(c) = 0.36 + 0.07 * strlen(key_title(c))
key_x = (pdf_width - key_width(1) - key_width(2) - key_width(3) - 2 * 0.3) / 2
do for [c = 1:3] {
  eval key_entry(10 + c, key_x, 0.46, key_title(c), c)
  key_x = key_x + key_width(c) + 0.3
}
plot NaN notitle
unset multiplot
