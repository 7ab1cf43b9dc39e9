# Shared settings of the figures. Every figure reads results/mean/CONFIG.csv: per row the steps
# and, for each logged figure NAME, NAME_mean, NAME_std and NAME_ci_low/NAME_ci_high over the
# paper's seeds. The lists (envs, bests, best_n, best_eta, figure_n, zoom_envs, the grid's axes) and
# paper_seeds (how many seeds a mean rests on when all are stored) come from the experiment
# registry, configs/experiments.mk, through the Makefile (GNUPLOT_VARS).
set datafile separator ","
set datafile columnheaders
set grid lc rgb "#dddddd"
# Keys above each panel, outside the plot area, so that no key hides a curve.
set key outside top center horizontal Left reverse samplen 2 nobox
set xlabel "environment steps (millions)"
set xrange [0:1]
set xtics 0.25
set format y "%g"
set style fill transparent solid 0.2 noborder

mean(config) = "results/mean/".config.".csv"
# How many seeds a configuration's mean curve rests on (its `runs` column; 0: none stored), and
# what a curve's key says when that is not all of them.
seeds_of(config) = int(system("cat ".mean(config)." 2>/dev/null | awk -F, 'NR == 2 { n = $NF } END { print n + 0 }'"))
seeds_note(config) = seeds_of(config) >= paper_seeds ? "" : seeds_of(config) == 0 ? " (not run)" : sprintf(" (%d of %d seeds)", seeds_of(config), paper_seeds)
# gnuplot leaves a missing file out of the key: a curve not run at all gets its key entry from
# `NaN ... title not_run(CONFIG, NAME)` instead (an empty title adds no entry).
not_run(config, name) = seeds_of(config) == 0 ? name." (not run)" : ""
# Whether results/mean/CONFIG.csv has the column NAME (from its header line; no file: no).
has_column(config, name) = strstrt(",".system("head -n 1 '".mean(config)."' 2>/dev/null").",", ",".name.",") > 0
color_micarl = "#1f77b4"; color_dqn = "#d62728"; color_a2c = "#2ca02c"
color_n10 = "#9467bd"; color_n20 = "#ff7f0e"; color_n50 = "#1f77b4"

# MicaRL's curve is its training reward (pi_i's own rollouts, as in the paper); the baselines'
# curves are their evaluation reward (rlberry's evaluations, as in the paper).
micarl_reward = "reward"
baseline_reward = "eval_reward"
# The shaded band: band = "std" (the default, as the paper: mean +-1 standard deviation over
# the seeds) or "ci" (the 95% Student-t interval of the mean over the seeds; `make figures
# BAND=ci` draws figures/NAME-ci.png). band_words says which, in each figure's key.
if (!exists("band")) band = "std"
if (band ne "std" && band ne "ci") print "band must be std or ci, not ".band; exit status 2
band_suffix = band eq "ci" ? "-ci" : ""
band_words = band eq "ci" ? "shaded: 95% t interval of the mean" : "shaded: +-1 std over seeds"
# fmt = "png" (the default) or "pdf": `eval terminal(NAME, WIDTH, HEIGHT, POINTS)` sets the
# terminal and figures/NAME.png (WIDTH x HEIGHT pixels, a POINTS-point font) or figures/NAME.pdf
# (vector, the same proportions, as wide as the article's text, pdf_width inches, so that it is
# printed at its own size: every text in it is pdf_points, 7-point type at the least).
if (!exists("fmt")) fmt = "png"
pdf_width = 6.6
pdf_points = 7
terminal(name, w, h, points) = fmt eq "pdf" \
  ? sprintf("set terminal pdfcairo size %.2fin,%.2fin font 'Sans,%g' noenhanced; set output 'figures/%s%s.pdf'", \
            pdf_width, pdf_width * h / w, pdf_points, name, band_suffix) \
  : sprintf("set terminal pngcairo size %d,%d font 'Sans,%g' noenhanced; set output 'figures/%s%s.png'", \
            w, h, points, name, band_suffix)
lo(name) = band eq "ci" ? column(name."_ci_low") : column(name."_mean") - column(name."_std")
hi(name) = band eq "ci" ? column(name."_ci_high") : column(name."_mean") + column(name."_std")
mid(name) = column(name."_mean")
# On a log axis the band's lower edge is clipped at 1/100 of the mean where mean - std is not
# positive (a log axis has no zero); the figures that use it say so.
lo_log(name) = lo(name) > 0 ? lo(name) : mid(name) / 100.0
log_band_words = band eq "std" ? " (on log axes clipped at mean/100)" : ""
million_steps(dummy) = column("steps") / 1e6
# A registry pair CONFIG:SUFFIX (fan_pairs, long_pairs): CONFIG, SUFFIX, and the variant CONFIG-SUFFIX.
config_of(pair) = pair[1:strstrt(pair, ":") - 1]
suffix_of(pair) = pair[strstrt(pair, ":") + 1:]
variant_of(pair) = config_of(pair)."-".suffix_of(pair)
