# Figure "seeds" (not in the paper): each seed's return curve, one panel per configuration of
# Figs. 3-5: per environment (rows, named on the left, one y range per row) MicaRL with each n of
# figure_n (10, 20, 50) at the environment's best eta, then DQN and A2C. The curve is the one the paper plots: MicaRL's training
# reward, the baselines' evaluation reward. Where the mean hides two modes (MountainCar: some seeds
# learn, others stay at -200) the seeds show them. Reads results/runs/CONFIG/seedK.csv directly,
# seeds 1 to `seeds` (5, the paper's; `make figure-seeds FIGURE_SEEDS=10` draws ten). One key for
# all the panels at the top. Where curves coincide (at -200) each seed stays visible: seed 1 is
# drawn widest and first, each next one narrower over it, and each carries a few markers of its own
# shape, at steps of its own (no two seeds' markers at one step).
load "figures/common.gp"
band_suffix = ""  # (no band here)
if (!exists("seeds")) seeds = 5
fig_w = 2000; fig_h = 2415
eval terminal("seeds", fig_w, fig_h, png_points(fig_w))
# Inches: the frames' left edge, the gaps between frames, the right margin, the first frame's
# top, a frame's height (its width fills the rest).
nn = words(figure_n)
columns = nn + 2
left = 0.72; gap_x = 0.22; right = 0.1; top = 0.86; height = 1.3; gap_y = 0.5
width = (pdf_width - left - right - (columns - 1) * gap_x) / columns
etas = ""
do for [e = 1:words(envs)] { etas = etas.(e > 1 ? ", " : "").short_env(word(envs, e))." ".word(best_eta, e) }
set multiplot title sprintf("each seed's return (seeds 1-%d): MicaRL's training reward, DQN's and A2C's evaluation reward\n", seeds). \
                    "MicaRL at each environment's best η: ".etas
run(config, k) = "results/runs/".config."/seed".k.".csv"
# Seed 1 widest, each next one narrower; markers every `marker_every` rows, seed k's from row
# (k - 1/2) marker_every / seeds on.
seed_width(k) = 0.7 + 3.5 * (seeds - k) / (seeds > 1 ? seeds - 1.0 : 1.0)
seed_color(k) = word("#1f77b4 #d62728 #2ca02c #9467bd #ff7f0e #8c564b #e377c2 #7f7f7f #bcbd22 #17becf", (k - 1) % 10 + 1)
seed_point(k) = word("4 6 8 10 12 14 5 7 9 11", (k - 1) % 10 + 1) + 0
marker_every = 30
marker_from(k) = int((k - 0.5) * marker_every / seeds)
do for [k = 1:seeds] { set style line 30 + k lw seed_width(k) lc rgb seed_color(k) pt seed_point(k) ps 0.45 }
unset key
unset xlabel
unset ylabel
# The key, a line under the header, drawn with the first panel: an entry per seed ("seed K", or
# "K" after a "seed:" when there are more than six).
key_step = seeds <= 6 ? 1.05 : 0.58
key_x = (pdf_width - seeds * key_step) / 2 + 0.15
if (seeds > 6) { set label 9 "seed:" at screen at_x(key_x - 0.05), at_y(0.49) right }
do for [k = 1:seeds] { eval key_entry_point(40 + k, key_x + (k - 1) * key_step, 0.49, (seeds <= 6 ? sprintf("seed %d", k) : sprintf("%d", k)), 30 + k) }
set label 1 "environment steps (millions)" at screen at_x(left + (pdf_width - left - right) / 2), \
  at_y(top + words(envs) * height + (words(envs) - 1) * gap_y + 0.3) center
do for [e = 1:words(envs)] {
  env = word(envs, e)
  eta = "eta".word(best_eta, e)
  config_of_column(c) = c <= nn ? "micarl-".env."-n".word(figure_n, c)."-".eta : c == nn + 1 ? "dqn-".env : "a2c-".env
  reward_of_column(c) = c <= nn ? micarl_reward : baseline_reward
  # One y range for the row: every seed of its panels.
  eval y_reset
  do for [c = 1:columns] { do for [k = 1:seeds] { eval y_add(run(config_of_column(c), k), 'column(reward_of_column(c))') } }
  eval y_linear(6)
  do for [c = 1:columns] {
    config = config_of_column(c)
    reward = reward_of_column(c)
    set title (c <= nn ? "MicaRL n = ".word(figure_n, c) : c == nn + 1 ? "DQN" : "A2C")
    if (c == 1) {
      set label 2 env at screen at_x(0.1), at_y(top + (e - 1) * (height + gap_y) + height / 2) center rotate by 90
    } else {
      unset label 2
    }
    set format y (c == 1 ? "%g" : "")
    eval panel(left + (c - 1) * (width + gap_x), top + (e - 1) * (height + gap_y), width, height)
    # (no x tick label at the right end where the next panel's "0" would stand beside it: common.gp)
    if (c < columns) { eval xtics_open_right } else { eval xtics_all }
    plot for [k = 1:seeds] run(config, k) using (million_steps(0)):(column(reward)) with lines ls 30 + k notitle, \
         for [k = 1:seeds] run(config, k) every marker_every::marker_from(k) using (million_steps(0)):(column(reward)) \
           with points ls 30 + k lw 1 notitle
    unset label 1; unset label 9
    do for [k = 1:seeds] { eval unset_entry(40 + k) }
  }
}
unset multiplot
