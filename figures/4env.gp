# Figure "4env" (paper Fig. 4): per environment (rows), reward, loss, normalised entropy and KL
# between successive policies (columns); entropy and KL for MicaRL and A2C only (DQN has no policy
# iteration). One key for all the panels at the top; a curve not drawn from all the seeds is listed
# at the figure's foot. The x tick labels at the right end of a row's first three panels are left
# out (common.gp's xtics_open_right): the next panel's lowest y tick label stands beside them.
# Reward: MicaRL's training reward, the baselines' evaluation reward. Loss: each algorithm's own
# residual (MicaRL: Bellman residual of its delta targets; DQN: TD error; A2C: critic error).
# KL: sum over actions of pi_new (log pi_new - log pi_old), no smoothing constant.
# Which value per 10 000 steps: MicaRL's row is one iteration, and its loss, entropy and KL are
# that iteration's. The baselines' loss (and A2C's entropy and KL) are those of the last update of
# each row (columns loss_last, entropy_last, kl_last: DQN's last gradient step, A2C's last update),
# the quantity rlberry logged and the paper plotted, noisier than the means over the row's updates
# (loss, entropy, kl) that the files also hold. A mean file written before those columns existed
# has only the row mean: it is drawn instead, and the panel's title says so ("A2C: row mean").
load "figures/common.gp"
# The curves not drawn from all the seeds, listed at the figure's foot (common.gp).
do for [k = 1:words(envs)] {
  env = word(envs, k)
  notes = notes.note(short_env(env)." MicaRL", "micarl-".env."-".word(bests, k)).note(short_env(env)." DQN", "dqn-".env).note(short_env(env)." A2C", "a2c-".env)
}
fig_w = 1600; fig_h = 2015 + int(note_lines(0) * note_line * fig_w / pdf_width)
eval terminal("4env", fig_w, fig_h, png_points(fig_w))
# Inches: the frames' left edge, the gaps between frames, the right margin, the first frame's
# top, a frame's height (its width fills the rest).
left = 0.5; gap_x = 0.5; right = 0.12; top = 1.0; height = 1.3; gap_y = 0.56
columns = 4
width = (pdf_width - left - right - (columns - 1) * gap_x) / columns
set multiplot title "mean over seeds; ".band_words.log_band_words."\nreward: MicaRL's training reward, the baselines' evaluation reward; entropy: normalised\n" . \
                   "KL: KL(new ‖ old); the baselines' loss, entropy and KL: their last update of each row"
unset key
unset xlabel
bottom = top + words(envs) * height + (words(envs) - 1) * gap_y
set label 1 "environment steps (millions)" at screen at_x(left + (pdf_width - left - right) / 2), at_y(bottom + 0.3) center
eval foot_notes(bottom + 0.42)
# A baseline's column for NAME: NAME_last when its mean file has it, else NAME; and what the
# panel's title says when it is the row mean.
last_or_mean(config, name) = has_column(config, name."_last_mean") ? name."_last" : name
mean_note(algo, column) = strstrt(column, "_last") ? "" : "; ".algo.": row mean"
do for [k = 1:words(envs)] {
  env = word(envs, k)
  m = "micarl-".env."-".word(bests, k)
  dqn = "dqn-".env; a2c = "a2c-".env
  dqn_loss = last_or_mean(dqn, "loss")
  a2c_loss = last_or_mean(a2c, "loss")
  a2c_entropy = last_or_mean(a2c, "entropy")
  a2c_kl = last_or_mean(a2c, "kl")
  row_top = top + (k - 1) * (height + gap_y)
  # Reward.
  eval xtics_open_right
  set title short_env(env).": reward"
  eval panel(left, row_top, width, height)
  eval y_reset
  eval y_add(mean(m), 'lo_or_mid(micarl_reward)'); eval y_add(mean(m), 'hi_or_mid(micarl_reward)')
  eval y_add(mean(dqn), 'lo_or_mid(baseline_reward)'); eval y_add(mean(dqn), 'hi_or_mid(baseline_reward)')
  eval y_add(mean(a2c), 'lo_or_mid(baseline_reward)'); eval y_add(mean(a2c), 'hi_or_mid(baseline_reward)')
  eval y_linear(4)
  plot mean(m) using (million_steps(0)):(lo(micarl_reward)):(hi(micarl_reward)) with filledcurves lc rgb color_micarl notitle, \
       mean(dqn) using (million_steps(0)):(lo(baseline_reward)):(hi(baseline_reward)) with filledcurves lc rgb color_dqn notitle, \
       mean(a2c) using (million_steps(0)):(lo(baseline_reward)):(hi(baseline_reward)) with filledcurves lc rgb color_a2c notitle, \
       mean(m) using (million_steps(0)):(mid(micarl_reward)) with lines ls 1 notitle, \
       mean(dqn) using (million_steps(0)):(mid(baseline_reward)) with lines ls 2 notitle, \
       mean(a2c) using (million_steps(0)):(mid(baseline_reward)) with lines ls 3 notitle
  unset label 1; unset label 99
  # Loss (log scale).
  set title short_env(env).": loss".mean_note("DQN", dqn_loss).mean_note("A2C", a2c_loss)
  eval panel(left + (width + gap_x), row_top, width, height)
  eval y_reset
  eval y_add(mean(m), 'positive(lo_log_or_mid("loss"))'); eval y_add(mean(m), 'positive(hi_or_mid("loss"))')
  eval y_add(mean(dqn), 'positive(lo_log_or_mid(dqn_loss))'); eval y_add(mean(dqn), 'positive(hi_or_mid(dqn_loss))')
  eval y_add(mean(a2c), 'positive(lo_log_or_mid(a2c_loss))'); eval y_add(mean(a2c), 'positive(hi_or_mid(a2c_loss))')
  eval y_log(5)
  plot mean(m) using (million_steps(0)):(lo_log("loss")):(hi("loss")) with filledcurves lc rgb color_micarl notitle, \
       mean(dqn) using (million_steps(0)):(lo_log(dqn_loss)):(hi(dqn_loss)) with filledcurves lc rgb color_dqn notitle, \
       mean(a2c) using (million_steps(0)):(lo_log(a2c_loss)):(hi(a2c_loss)) with filledcurves lc rgb color_a2c notitle, \
       mean(m) using (million_steps(0)):(mid("loss")) with lines ls 1 notitle, \
       mean(dqn) using (million_steps(0)):(mid(dqn_loss)) with lines ls 2 notitle, \
       mean(a2c) using (million_steps(0)):(mid(a2c_loss)) with lines ls 3 notitle
  # Normalised entropy.
  set title short_env(env).": entropy".mean_note("A2C", a2c_entropy)
  eval panel(left + 2 * (width + gap_x), row_top, width, height)
  unset logscale y
  set format y "%g"
  set yrange [0:1.05]
  set ytics 0.25
  plot mean(m) using (million_steps(0)):(lo("entropy")):(hi("entropy")) with filledcurves lc rgb color_micarl notitle, \
       mean(a2c) using (million_steps(0)):(lo(a2c_entropy)):(hi(a2c_entropy)) with filledcurves lc rgb color_a2c notitle, \
       mean(m) using (million_steps(0)):(mid("entropy")) with lines ls 1 notitle, \
       mean(a2c) using (million_steps(0)):(mid(a2c_entropy)) with lines ls 3 notitle
  # KL (log scale).
  eval xtics_all
  set title short_env(env).": KL".mean_note("A2C", a2c_kl)
  eval panel(left + 3 * (width + gap_x), row_top, width, height)
  eval y_reset
  eval y_add(mean(m), 'positive(lo_log_or_mid("kl"))'); eval y_add(mean(m), 'positive(hi_or_mid("kl"))')
  eval y_add(mean(a2c), 'positive(lo_log_or_mid(a2c_kl))'); eval y_add(mean(a2c), 'positive(hi_or_mid(a2c_kl))')
  eval y_log(5)
  plot mean(m) using (million_steps(0)):(lo_log("kl")):(hi("kl")) with filledcurves lc rgb color_micarl notitle, \
       mean(a2c) using (million_steps(0)):(lo_log(a2c_kl)):(hi(a2c_kl)) with filledcurves lc rgb color_a2c notitle, \
       mean(m) using (million_steps(0)):(mid("kl")) with lines ls 1 notitle, \
       mean(a2c) using (million_steps(0)):(mid(a2c_kl)) with lines ls 3 notitle
}
eval key_strip(0.565, 0.15)
set key width 0
plot NaN with lines ls 1 title "MicaRL", \
     NaN with lines ls 2 title "DQN", \
     NaN with lines ls 3 title "A2C"
unset multiplot
