# Shared settings of the figures. Every figure reads results/mean/CONFIG.csv: per row the steps
# and, for each logged figure NAME, NAME_mean, NAME_std and NAME_ci_low/NAME_ci_high over the
# paper's seeds. The lists (envs, bests, best_n, best_eta, figure_n, zoom_envs, the grid's axes) and
# paper_seeds (how many seeds a mean rests on when all are stored) come from the experiment
# registry, configs/experiments.mk, through the Makefile (GNUPLOT_VARS).
set datafile separator ","
# The figures' texts are UTF-8 (±, ‖, η): the cairo terminals draw them as such.
set encoding utf8
set datafile columnheaders
set grid lc rgb "#dddddd"
# Keys outside the plot areas, so that no key hides a curve: one key for the whole figure in a
# line of its own under the header (key_strip, key_entry below), or a key above each panel.
set key outside top center horizontal Left reverse samplen 2 nobox
set xlabel "environment steps (millions)"
# The steps plotted, in millions (x_low, x_high: for a figure that needs them, e.g. in a `stats`),
# a labelled tick every x_step.
x_low = 0; x_high = 1; x_step = 0.5
set xrange [x_low:x_high]
set xtics x_step
# A panel with another at its right, whose lowest y tick label stands just right of this one's last
# x tick label ("1 1e-10"): `eval xtics_open_right` keeps the tick at x_high but not its label (the
# panel at the row's right end, and the figure's x label, give the scale); `eval xtics_all` brings it back.
xtics_open_right = "set xtics x_low, x_step, x_high - x_step / 2; set xtics add ('' x_high)"
xtics_all = "set xtics x_step"
set mxtics 2
set format y "%g"
# A panel's title just above its frame (gnuplot's default leaves a line's height between them).
set title offset 0,-0.3
set style fill transparent solid 0.2 noborder

mean(config) = "results/mean/".config.".csv"
# How many seeds a configuration's mean curve rests on (its `runs` column; 0: none stored), and
# what a curve's key says when that is not all of them.
seeds_of(config) = int(system("cat ".mean(config)." 2>/dev/null | awk -F, 'NR == 2 { n = $NF } END { print n + 0 }'"))
seeds_note(config) = seeds_of(config) >= paper_seeds ? "" : seeds_of(config) == 0 ? " (not run)" : sprintf(" (%d of %d seeds)", seeds_of(config), paper_seeds)
# The same for a curve with a band: one seed has no spread, so its curve has no band, and says so.
band_note(config) = seeds_of(config) != 1 ? seeds_note(config) : paper_seeds > 1 ? sprintf(" (1 of %d seeds, no band)", paper_seeds) : " (1 seed, no band)"
# A figure with one key for all its panels lists at its foot, under its panels, what a key would
# say of each curve not drawn from all the seeds: `notes = notes.note(NAME, CONFIG)` for each
# curve before the terminal is set ("; CartPole DQN (3 of 5 seeds)", nothing when all are stored),
# then the figure is note_lines(0) * note_line inches taller and `eval foot_notes(TOP)` writes
# them from TOP inches down, at most 95 characters a line.
notes = ""
note_line = 0.15
note(name, config) = seeds_of(config) >= paper_seeds ? "" : "; ".name.band_note(config)
note_words(dummy) = "not drawn from all the seeds: ".notes[3:]
note_lines(dummy) = notes eq "" ? 0 : int(system("echo '".note_words(0)."' | fold -s -w 95 | wc -l"))
foot_notes(t) = notes eq "" ? "" : sprintf("set label 99 \"%s\" at screen %.5f,%.5f left", \
  system("echo '".note_words(0)."' | fold -s -w 95 | sed 's/ *$//' | awk '{ printf \"%s%s\", (NR > 1 ? \"\\\\n\" : \"\"), $0 }'"), at_x(0.1), at_y(t + note_line / 2))
# Whether results/mean/CONFIG.csv has the column NAME (from its header line; no file: no).
has_column(config, name) = strstrt(",".system("head -n 1 '".mean(config)."' 2>/dev/null").",", ",".name.",") > 0
color_micarl = "#1f77b4"; color_dqn = "#d62728"; color_a2c = "#2ca02c"
color_n10 = "#9467bd"; color_n20 = "#ff7f0e"; color_n50 = "#1f77b4"
# The algorithms' lines, the same in every figure: curves that coincide (MountainCar's -200) all
# stay visible, MicaRL's widest and drawn first, DQN's narrower over it, A2C's narrowest and dashed.
set style line 1 lw 3.2 lc rgb color_micarl
set style line 2 lw 1.8 lc rgb color_dqn
set style line 3 lw 1.1 dt (6, 3) lc rgb color_a2c
# An environment's name without its version (CartPole-v1: CartPole), for short panel titles.
short_env(env) = strstrt(env, "-v") > 1 ? env[1:strstrt(env, "-v") - 1] : env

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
band_words = band eq "ci" ? "shaded: 95% t interval of the mean" : "shaded: ±1 std over seeds"
# fmt = "png" (the default) or "pdf": `eval terminal(NAME, WIDTH, HEIGHT, POINTS)` sets the
# terminal and figures/NAME.png (WIDTH x HEIGHT pixels, a POINTS-point font) or figures/NAME.pdf
# (vector, the same proportions, as wide as the article's text, pdf_width inches, so that it is
# printed at its own size: every text in it is pdf_points, 7-point type at the least; pdfcairo's
# default fontscale is 0.5, which would print it at half that, so the PDF terminal sets 1).
# POINTS = png_points(WIDTH) gives the PNG the PDF's proportions of text to figure, and its lines
# and points are widened alike (pngcairo draws lw 1 one pixel wide, pdfcairo half a point; its
# points are half the PDF's): the PNG is then the PDF's layout, drawn in pixels.
if (!exists("fmt")) fmt = "png"
pdf_width = 6.6
pdf_points = 7
png_points(w) = w * pdf_points / (72.0 * pdf_width)
terminal(name, w, h, points) = fmt eq "pdf" \
  ? sprintf("set terminal pdfcairo size %.2fin,%.2fin font 'Sans,%g' fontscale 1 noenhanced; set output 'figures/%s%s.pdf'", \
            pdf_width, pdf_width * h / w, pdf_points, name, band_suffix) \
  : sprintf("set terminal pngcairo size %d,%d font 'Sans,%g' linewidth %.3f pointscale %.3f noenhanced; set output 'figures/%s%s.png'", \
            w, h, points, w * 0.5 / (72.0 * pdf_width), w / (72.0 * pdf_width), name, band_suffix)
# Placing panels in inches of the PDF (the PNG in proportion), from the figure's top left corner:
# set fig_w and fig_h (the terminal's WIDTH and HEIGHT) first; `eval panel(LEFT, TOP, WIDTH, HEIGHT)`
# puts the next plot's frame there; at_x(INCHES) and at_y(INCHES from the top) are screen
# coordinates, for keys and labels.
fig_h_in(dummy) = pdf_width * fig_h / fig_w
at_x(inches) = inches / pdf_width
at_y(inches) = 1 - inches / fig_h_in(0)
panel(l, t, w, h) = sprintf("set lmargin at screen %.5f; set rmargin at screen %.5f; set tmargin at screen %.5f; set bmargin at screen %.5f", \
                            at_x(l), at_x(l + w), at_y(t), at_y(t + h))
# A figure's one key, in a strip of its own across the figure (TOP and HEIGHT in inches): `eval
# key_strip(TOP, HEIGHT)`, then a plot of NaN curves, one per key entry, as the last plot of the
# multiplot (the strip unsets the frame, ticks, title, labels and grid: nothing after it draws them).
key_strip(t, h) = panel(0.05, t, pdf_width - 0.1, h). \
  "; unset border; unset tics; unset title; unset xlabel; unset ylabel; unset grid; unset label; unset arrow; unset object; unset logscale; unset colorbox;" . \
  " set xrange [0:1]; set yrange [0:1]; set key inside center center horizontal maxrows 1 Left reverse samplen 3 width -4 nobox"
# A key entry drawn by hand, where a gnuplot key would not fit (gnuplot fits a key to its own
# panel's width): a sample line 0.3 inches long from X inches and TEXT after it, centred on Y
# inches from the top, in line style STYLE (a `set style line` number). `eval key_entry(TAG, X, Y,
# TEXT, STYLE)` sets arrow TAG and label TAG; each next plot draws them, until `eval unset_entry(TAG)`.
key_entry(tag, x, y, text, style) = sprintf("set arrow %d from screen %.5f,%.5f to screen %.5f,%.5f nohead front ls %d; set label %d \"%s\" at screen %.5f,%.5f left front", \
  tag, at_x(x), at_y(y), at_x(x + 0.3), at_y(y), style, tag, text, at_x(x + 0.36), at_y(y))
# key_entry_point(...): the same with the style's point in the middle of the sample (label TAG + 100).
key_entry_point(tag, x, y, text, style) = key_entry(tag, x, y, text, style). \
  sprintf("; set label %d '' at screen %.5f,%.5f point ls %d front", tag + 100, at_x(x + 0.15), at_y(y), style)
unset_entry(tag) = sprintf("unset arrow %d; unset label %d; unset label %d", tag, tag, tag + 100)
# Each panel's y range and ticks from its data, so that a short panel gets a few readable ticks and
# a curve at an extreme of the data (CartPole's 500, MountainCar's -200) stays off the frame:
# `eval y_reset`, then per curve `eval y_add(FILE, 'EXPR')` (EXPR: an expression of the file's
# columns, as in a plot's `using`; a file not there adds nothing), then `eval y_linear(N)` (a step
# of 1, 2 or 5 times a power of ten, at most N of them over the data; the range wider each side by
# y_pad_frac of the data's range: 5%, unless the figure sets it)
# or `eval y_log(N)` (log scale, ticks every k decades, at most N of them; labels 1eK). No data:
# [0:1] (linear) or [0.1:1] (log), so that an empty panel still draws.
# (y_reset also leaves a linear y axis with a positive range: stats warns on a range that a log
# axis of the panel before left behind.)
y_reset = "y_low = NaN; y_high = NaN; unset logscale y; set yrange [0:1]"
y_add(file, expr) = sprintf("undefine STATS_*; if (system(\"test -f '%s' && echo 1\") eq '1') { stats [*:*][*:*] '%s' using (%s) nooutput }; eval y_take", file, file, expr)
# (After a `stats` of one's own, e.g. of a command's output: `eval y_take` adds its range.)
y_take = "if (exists('STATS_min')) { y_low = y_low < STATS_min ? y_low : STATS_min; y_high = y_high > STATS_max ? y_high : STATS_max }"
nice_step(span, n) = (step_r = span / n, step_p = 10.0 ** floor(log10(step_r)), step_m = step_r / step_p, \
                      (step_m <= 1.001 ? 1 : step_m <= 2.001 ? 2 : step_m <= 5.001 ? 5 : 10) * step_p)
y_pad_frac = 0.05
y_pad(dummy) = y_high > y_low ? y_pad_frac * (y_high - y_low) : (y_low != 0 ? y_pad_frac * abs(y_low) : 1)
y_linear(n) = sprintf("unset logscale y; set format y '%%g'; if (y_low == y_low) { set yrange [y_low - y_pad(0):y_high + y_pad(0)]; set ytics nice_step(y_high - y_low + 2 * y_pad(0), %d) } else { set yrange [0:1]; set ytics 0.5 }", n)
y_log(n) = sprintf("set logscale y; set format y '1e%%T'; if (y_low == y_low && y_low > 0) { log_lo = floor(log10(y_low)); log_hi = ceil(log10(y_high)); log_hi = log_hi > log_lo ? log_hi : log_lo + 1; log_k = ceil((log_hi - log_lo) / %d.0); log_lo = log_k * floor(log_lo / (1.0 * log_k)); log_hi = log_lo + log_k * ceil((log_hi - log_lo) / (1.0 * log_k)); set yrange [10.0 ** log_lo:10.0 ** log_hi]; set ytics 10.0 ** log_k } else { set yrange [0.1:1]; set ytics 10 }", n)
# Positive values only, for a log axis's range (a log axis has no zero).
positive(x) = x > 0 ? x : NaN
lo(name) = band eq "ci" ? column(name."_ci_low") : column(name."_mean") - column(name."_std")
hi(name) = band eq "ci" ? column(name."_ci_high") : column(name."_mean") + column(name."_std")
mid(name) = column(name."_mean")
# For a y range: the band's edge, or the mean where there is none (one seed's std or interval is
# not a number).
lo_or_mid(name) = lo(name) == lo(name) ? lo(name) : mid(name)
hi_or_mid(name) = hi(name) == hi(name) ? hi(name) : mid(name)
# On a log axis the band's lower edge is clipped at 1/100 of the mean where mean - std is not
# positive (a log axis has no zero); the figures that use it say so.
lo_log(name) = lo(name) > 0 ? lo(name) : mid(name) / 100.0
# (and for a log axis's range: that edge, or the mean where there is no band)
lo_log_or_mid(name) = lo(name) == lo(name) ? lo_log(name) : mid(name)
log_band_words = band eq "std" ? " (on log axes clipped at mean/100)" : ""
million_steps(dummy) = column("steps") / 1e6
# A registry pair CONFIG:SUFFIX (fan_pairs, long_pairs): CONFIG, SUFFIX, and the variant CONFIG-SUFFIX.
config_of(pair) = pair[1:strstrt(pair, ":") - 1]
suffix_of(pair) = pair[strstrt(pair, ":") + 1:]
variant_of(pair) = config_of(pair)."-".suffix_of(pair)
