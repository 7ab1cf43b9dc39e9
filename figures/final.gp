# Figure "final" (not in the paper): per environment and algorithm, each seed's final
# reward (its mean over the last 10 rows, the last 100 000 steps) as a point, and the
# interquartile mean (IQM) over the seeds with its 95% expanded percentile bootstrap interval (the
# percentile interval with its tails widened for small samples; results/final.csv), as the
# library rliable draws them. The reward is the one the paper plots: MicaRL's training reward,
# the baselines' evaluation reward. Reads results/final_seeds.csv and results/final.csv
# (`micarl summarize --final`). The seeds' points stand left of each algorithm's tick, spread by
# seed number so that equal values stay visible; the IQM (an open square) and its interval stand
# right of it, the interval drawn last, over the square, its end bars wider than the square (a
# narrow interval shows as two bars sticking out of the square's sides).
load "figures/common.gp"
band_suffix = ""  # (no band here)
# Each panel's y range 8% of its data's range wider each side (common.gp's y_pad_frac), so that no
# point or bar touches the frame (MountainCar's -200, Pendulum's -140), and up to 6 ticks rather
# than 5, so that a panel whose points gather at one end (Pendulum's) has a tick near them.
y_pad_frac = 0.08
fig_w = 1600; fig_h = 1165
eval terminal("final", fig_w, fig_h, png_points(fig_w))
# Two columns of panels. Inches: the frames' left edge, the gap between the columns, the right
# margin, the first row's top, a frame's height, the gap between rows.
left = 0.66; gap_x = 0.6; right = 0.1; top = 0.86; height = 1.5; gap_y = 0.6
panels = words(envs)
columns = 2
width = (pdf_width - left - right - (columns - 1) * gap_x) / columns
unset xlabel
unset ylabel
set grid noxtics ytics
unset mxtics
set key off
set multiplot title sprintf("each seed's final return (points) and the IQM over the seeds (open squares)\nwith its 95%% expanded bootstrap interval (bars; it under-covers at %d seeds)\nMicaRL's training reward, DQN's and A2C's evaluation reward", paper_seeds)
seeds_file = "results/final_seeds.csv"
final = "results/final.csv"
set xrange [0.45:3.55]
set xtics ("MicaRL" 1, "DQN" 2, "A2C" 3) scale 0
set errorbars 2.5
# (gnuplot leaves a gap, filled with the background, around an error bar's point: none here, where
# the bar is drawn over the square)
set pointintervalbox 0.001
# Algorithm k's configuration and the column it is judged on.
config(k, env, best) = k == 1 ? "micarl-".env."-".best : k == 2 ? "dqn-".env : "a2c-".env
reward_of(k) = k == 1 ? "reward" : "eval_reward"
color_of(k) = k == 1 ? color_micarl : k == 2 ? color_dqn : color_a2c
# A seed's point, left of the tick, spread sideways by its seed number (seeds 1 to paper_seeds over
# 0.3); the IQM right of it. Rows of other configurations are NaN in both coordinates (so that they
# do not stretch the panel's y range).
spread(seed) = paper_seeds > 1 ? 0.3 * (seed - 1) / (paper_seeds - 1.0) : 0.15
at(k, c) = strcol("config") eq c ? k - 0.38 + spread(column("seed")) : NaN
only(c, name) = strcol("config") eq c ? column(name) : NaN
do for [e = 1:panels] {
  env = word(envs, e)
  best = word(bests, e)
  set title env
  frame_top = top + ((e - 1) / columns) * (height + gap_y)
  if ((e - 1) % columns == 0) {
    set label 4 "final return" at screen at_x(0.12), at_y(frame_top + height / 2) center rotate by 90
  } else {
    unset label 4
  }
  eval panel(left + ((e - 1) % columns) * (width + gap_x), frame_top, width, height)
  eval y_reset
  do for [k = 1:3] {
    eval y_add(seeds_file, 'only(config(k, env, best), reward_of(k))')
    eval y_add(final, 'only(config(k, env, best), reward_of(k)."_iqm_ci_low")')
    eval y_add(final, 'only(config(k, env, best), reward_of(k)."_iqm_ci_high")')
  }
  eval y_linear(6)
  plot for [k = 1:3] seeds_file using (at(k, config(k, env, best))):(only(config(k, env, best), reward_of(k))) \
         with points pt 7 ps 0.55 lc rgb color_of(k), \
       for [k = 1:3] final using (strcol("config") eq config(k, env, best) ? k + 0.22 : NaN): \
         (only(config(k, env, best), reward_of(k)."_iqm")) \
         with points pt 4 ps 0.7 lw 1.2 lc rgb color_of(k), \
       for [k = 1:3] final using (strcol("config") eq config(k, env, best) ? k + 0.22 : NaN): \
         (only(config(k, env, best), reward_of(k)."_iqm")): \
         (only(config(k, env, best), reward_of(k)."_iqm_ci_low")): \
         (only(config(k, env, best), reward_of(k)."_iqm_ci_high")) \
         with yerrorbars pt 7 ps 0 lw 1.5 lc rgb color_of(k)
}
unset multiplot
