# Figure "4env" (paper Fig. 3): per environment, reward, loss, normalised entropy and KL between
# successive policies; entropy and KL for MicaRL and A2C only (DQN has no policy iteration).
# Reward: MicaRL's training reward, the baselines' evaluation reward. Loss: each algorithm's own
# residual (MicaRL: Bellman residual of its delta targets; DQN: TD error; A2C: critic error).
# KL: sum over actions of pi_new (log pi_new - log pi_old), no smoothing constant.
load "figures/common.gp"
eval terminal("4env", 1600, 1400, 9)
set multiplot layout 4,4 title "mean over seeds; ".band_words
envs = "CartPole-v1 Acrobot-v1 Pendulum-v1 MountainCar-v0"
bests = best_cartpole." ".best_acrobot." ".best_pendulum." ".best_mountaincar
do for [k = 1:4] {
  env = word(envs, k)
  m = "micarl-".env."-".word(bests, k)
  set title env." - reward"
  unset logscale y
  set yrange [*:*]
  plot mean(m) using (million_steps(0)):(lo(micarl_reward)):(hi(micarl_reward)) with filledcurves lc rgb color_micarl notitle, \
       mean(m) using (million_steps(0)):(mid(micarl_reward)) with lines lw 2 lc rgb color_micarl title "MicaRL".seeds_note(m), \
       mean("dqn-".env) using (million_steps(0)):(lo(baseline_reward)):(hi(baseline_reward)) with filledcurves lc rgb color_dqn notitle, \
       mean("dqn-".env) using (million_steps(0)):(mid(baseline_reward)) with lines lw 2 lc rgb color_dqn title "DQN".seeds_note("dqn-".env), \
       mean("a2c-".env) using (million_steps(0)):(lo(baseline_reward)):(hi(baseline_reward)) with filledcurves lc rgb color_a2c notitle, \
       mean("a2c-".env) using (million_steps(0)):(mid(baseline_reward)) with lines lw 2 lc rgb color_a2c title "A2C".seeds_note("a2c-".env)
  set title env." - loss"
  set logscale y
  plot mean(m) using (million_steps(0)):(mid("loss")) with lines lw 2 lc rgb color_micarl title "MicaRL", \
       mean("dqn-".env) using (million_steps(0)):(mid("loss")) with lines lw 2 lc rgb color_dqn title "DQN", \
       mean("a2c-".env) using (million_steps(0)):(mid("loss")) with lines lw 2 lc rgb color_a2c title "A2C"
  set title env." - normalised entropy"
  unset logscale y
  set yrange [0:1.05]
  plot mean(m) using (million_steps(0)):(lo("entropy")):(hi("entropy")) with filledcurves lc rgb color_micarl notitle, \
       mean(m) using (million_steps(0)):(mid("entropy")) with lines lw 2 lc rgb color_micarl title "MicaRL", \
       mean("a2c-".env) using (million_steps(0)):(lo("entropy")):(hi("entropy")) with filledcurves lc rgb color_a2c notitle, \
       mean("a2c-".env) using (million_steps(0)):(mid("entropy")) with lines lw 2 lc rgb color_a2c title "A2C"
  set title env." - KL(new || old)"
  set logscale y
  set yrange [*:*]
  plot mean(m) using (million_steps(0)):(mid("kl")) with lines lw 2 lc rgb color_micarl title "MicaRL", \
       mean("a2c-".env) using (million_steps(0)):(mid("kl")) with lines lw 2 lc rgb color_a2c title "A2C"
}
unset multiplot
