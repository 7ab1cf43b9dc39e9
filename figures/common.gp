# Shared settings of the figures. Every figure reads results/mean/CONFIG.csv: per row the steps
# and, for each logged figure NAME, NAME_mean, NAME_std and NAME_ci_low/NAME_ci_high over the
# five seeds.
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
color_micarl = "#1f77b4"; color_dqn = "#d62728"; color_a2c = "#2ca02c"
color_n10 = "#9467bd"; color_n20 = "#ff7f0e"; color_n50 = "#1f77b4"

# MicaRL's curve is its training reward (pi_i's own rollouts, as in the paper); the baselines'
# curves are their evaluation reward (rlberry's evaluations, as in the paper).
micarl_reward = "reward"
baseline_reward = "eval_reward"
# The shaded band: band = "std" (the default, as the paper: mean +-1 standard deviation over
# the seeds) or "ci" (the 95% bootstrap interval of the mean over the seeds; `make figures
# BAND=ci` draws figures/NAME-ci.png). band_words says which, in each figure's key.
if (!exists("band")) band = "std"
if (band ne "std" && band ne "ci") print "band must be std or ci, not ".band; exit status 2
band_suffix = band eq "ci" ? "-ci" : ""
band_words = band eq "ci" ? "shaded: 95% bootstrap interval of the mean" : "shaded: +-1 std over seeds"
lo(name) = band eq "ci" ? column(name."_ci_low") : column(name."_mean") - column(name."_std")
hi(name) = band eq "ci" ? column(name."_ci_high") : column(name."_mean") + column(name."_std")
mid(name) = column(name."_mean")
million_steps(dummy) = column("steps") / 1e6
