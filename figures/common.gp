# Shared settings of the figures. Every figure reads results/mean/CONFIG.csv: per row the steps
# and, for each logged figure NAME, NAME_mean and NAME_std over the five seeds.
set datafile separator ","
set datafile columnheaders
set terminal pngcairo size 1500,420 font "Sans,10" noenhanced
set grid lc rgb "#dddddd"
set key top left Left reverse samplen 2 box opaque
set xlabel "environment steps (millions)"
set xtics 0.25
set format y "%g"
set style fill transparent solid 0.2 noborder

mean(config) = "results/mean/".config.".csv"
# Whether results/mean/CONFIG.csv has the column NAME (from its header line; no file: no).
has_column(config, name) = strstrt(",".system("head -n 1 '".mean(config)."' 2>/dev/null").",", ",".name.",") > 0
color_micarl = "#1f77b4"; color_dqn = "#d62728"; color_a2c = "#2ca02c"
color_n10 = "#9467bd"; color_n20 = "#ff7f0e"; color_n50 = "#1f77b4"

# MicaRL's curve is its training reward (pi_i's own rollouts, as in the paper); the baselines'
# curves are their evaluation reward (rlberry's evaluations, as in the paper).
micarl_reward = "reward"
baseline_reward = "eval_reward"
lo(name) = column(name."_mean") - column(name."_std")
hi(name) = column(name."_mean") + column(name."_std")
mid(name) = column(name."_mean")
million_steps(dummy) = column("steps") / 1e6
