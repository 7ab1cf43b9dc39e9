# Figure "n" (paper appendix Fig. 4): MicaRL's training reward with n = 10, 20, 50 new units per
# iteration, at each environment's best eta; mean over five seeds, shaded +-1 std (or, with band="ci", the
# bootstrap interval of the mean: common.gp).
load "figures/common.gp"
eval terminal("n", 1800, 420, 10)
set multiplot layout 1,4 title "mean over seeds; ".band_words
envs = "CartPole-v1 Acrobot-v1 Pendulum-v1 MountainCar-v0"
bests = best_cartpole." ".best_acrobot." ".best_pendulum." ".best_mountaincar
do for [k = 1:4] {
  env = word(envs, k)
  eta = substr(word(bests, k), strstrt(word(bests, k), "-") + 1, 99)
  set title env." (eta = ".substr(eta, 4, 99).")"
  set ylabel "return"
  # No seed of any n stored: a fixed range, so that the empty panel still draws (its keys say "not run").
  stored = 0
  do for [n in "10 20 50"] { stored = stored + seeds_of("micarl-".env."-n".n."-".eta) }
  if (stored == 0) { set yrange [0:1] } else { set yrange [*:*] }
  plot for [n in "10 20 50"] mean("micarl-".env."-n".n."-".eta) using (million_steps(0)):(lo(micarl_reward)):(hi(micarl_reward)) \
         with filledcurves lc rgb value("color_n".n) notitle, \
       for [n in "10 20 50"] mean("micarl-".env."-n".n."-".eta) using (million_steps(0)):(mid(micarl_reward)) \
         with lines lw 2 lc rgb value("color_n".n) title "n = ".n.seeds_note("micarl-".env."-n".n."-".eta), \
       for [n in "10 20 50"] NaN with lines lw 2 lc rgb value("color_n".n) title not_run("micarl-".env."-n".n."-".eta, "n = ".n)
}
unset multiplot
