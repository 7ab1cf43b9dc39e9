# Figure "authors" (not in the paper): each seed of the authors' own code, run on this machine
# (`make authors-runs`; CartPole's are the anchors' runs of their code), against each of ours, one
# panel per pair of the registry's authors_figure (OURS:THEIRS, the pairs of the claims' rows A).
# The curve is MicaRL's training reward, the one their code logs. Ours: seeds 1 to `paper_seeds`;
# theirs: every run of theirs stored there and, lighter, each run in progress as far as it has
# come (a run that keeps no progress file, not at all; the authors-runs table of REPRODUCE.md
# says how far each is). One key for all the panels at the top. Where the curves coincide
# (MountainCar's -200, the plateaus after the rise) each stays visible: ours thin, solid and drawn
# first; theirs wider, dashed and drawn over them, each run of theirs with a filled triangle every
# few rows; a run in progress dotted, with an open circle every few rows, drawn last. The markers
# of a panel's runs of theirs (stored and in progress) stand at rows of their own (no two at one row).
load "figures/common.gp"
band_suffix = ""  # (no band here)
pairs = authors_figure
columns = 2
panel_rows = (words(pairs) + columns - 1) / columns
# Inches: the frames' left edge, the gap between the columns, the right margin; the header's and
# the key's room; per row the room above its frames (a title of two lines) and below them (tick
# labels and a gap); a frame's height, from the rows to fill at most 8.45 inches (1.6 at most).
left = 0.7; gap_x = 0.55; right = 0.12; header = 0.54; above = 0.4; below = 0.36
height = (8.45 - header - 0.42 + below) / panel_rows - above - below
height = height < 1.6 ? height : 1.6
figure_in = header + panel_rows * (above + height + below) + 0.42 - below
fig_w = 1800; fig_h = int(fig_w * figure_in / pdf_width + 0.5)
eval terminal("authors", fig_w, fig_h, png_points(fig_w))
width = (pdf_width - left - right - (columns - 1) * gap_x) / columns
# A panel's title: our configuration's name less its "micarl-" (and "sweep/": "(the grid)").
drop(s, prefix) = strstrt(s, prefix) == 1 ? s[strlen(prefix) + 1:] : s
short_name(config) = strstrt(config, "sweep/") == 1 ? drop(drop(config, "sweep/"), "micarl-")." (the grid)" : drop(config, "micarl-")
ours(pair, k) = "results/runs/".config_of(pair)."/seed".k.".csv"
# Their stored runs: every THEIRSK.csv there is (their seeds are their own grid's; the anchors'
# CartPole runs are numbered as the anchors give them).
theirs(pair) = system("ls results/".suffix_of(pair)."*.csv 2>/dev/null")
# Their runs in progress that keep their rows so far (THEIRSK.progress: key = value lines, each
# logged column a list; one written before the harness logged steps is left out), read as the
# CSV the figures read (common.gp): a header, steps,reward.
in_progress(pair) = system("grep -l '^steps = ' results/".suffix_of(pair)."*.progress 2>/dev/null")
progress_rows(file) = "< awk -F' = ' '$1 == \"steps\" { n = split($2, s, \" \") } $1 == \"reward\" { split($2, r, \" \") } " . \
                      "END { print \"steps,reward\"; for (i = 1; i <= n; ++i) print s[i] \",\" r[i] }' ".file
# The three kinds of curve.
set style line 21 lw 0.8 lc rgb "#1f77b4"
set style line 22 lw 1.6 dt 2 lc rgb "#d62728" pt 9 ps 0.6
set style line 23 lw 1.6 dt 3 lc rgb "#f08a8a" pt 6 ps 0.7
# The markers of a panel's `runs` runs of theirs: run j's (stored ones first, then those in
# progress) every marker_every(runs) rows, from row marker_from(j, runs) on: three rows apart
# from one run to the next.
marker_every(runs) = runs > 2 ? 3 * runs : 6
marker_from(j, runs) = int((j - 0.5) * marker_every(runs) / runs)
any_running = 0
do for [p = 1:words(pairs)] { any_running = any_running + words(in_progress(word(pairs, p))) }
set multiplot title sprintf("each seed's training reward: ours (seeds 1-%d) against the authors' code run here (their seeds)", paper_seeds)
unset key
unset xlabel
unset ylabel
set label 1 "environment steps (millions)" at screen at_x(left + (pdf_width - left - right) / 2), at_y(figure_in - 0.12) center
# The key, a line under the header, drawn with the first panel: an entry at each of three places.
eval key_entry(10, 0.6, 0.335, sprintf("ours (seeds 1-%d)", paper_seeds), 21)
eval key_entry_point(11, 2.3, 0.335, "theirs", 22)
if (any_running > 0) { eval key_entry_point(12, 3.5, 0.335, "theirs, a run in progress so far", 23) }
set title offset 0,-0.2
do for [p = 1:words(pairs)] {
  pair = word(pairs, p)
  files = theirs(pair)
  stored = words(files)
  running = in_progress(pair)
  frame_top = header + ((p - 1) / columns) * (above + height + below) + above
  x0 = left + ((p - 1) % columns) * (width + gap_x)
  set title sprintf("%s\ntheirs: %d run%s stored%s", short_name(config_of(pair)), stored, stored == 1 ? "" : "s", \
                    words(running) ? sprintf(", %d in progress", words(running)) : "")
  if ((p - 1) % columns == 0) {
    set label 4 "training reward" at screen at_x(0.12), at_y(frame_top + height / 2) center rotate by 90
  } else {
    unset label 4
  }
  eval panel(x0, frame_top, width, height)
  # The range of every curve of the panel.
  eval y_reset
  do for [k = 1:paper_seeds] { eval y_add(ours(pair, k), 'column("reward")') }
  do for [i = 1:words(files)] { eval y_add(word(files, i), 'column("reward")') }
  do for [i = 1:words(running)] {
    undefine STATS_*
    stats [*:*][*:*] progress_rows(word(running, i)) using 2 nooutput
    eval y_take
  }
  eval y_linear(5)
  # (gnuplot evaluates an empty `for` once: the clauses of theirs are added only when there is one)
  runs = stored + words(running)
  command = 'plot for [k = 1:paper_seeds] ours(pair, k) using (million_steps(0)):"reward" with lines ls 21 notitle'
  if (words(files) > 0) {
    command = command . ', for [i = 1:words(files)] word(files, i) using (million_steps(0)):"reward" with lines ls 22 notitle'
    command = command . ', for [i = 1:words(files)] word(files, i) every marker_every(runs)::marker_from(i, runs) using (million_steps(0)):"reward" with points ls 22 notitle'
  }
  if (words(running) > 0) {
    command = command . ', for [i = 1:words(running)] progress_rows(word(running, i)) using ($1 / 1e6):2 with lines ls 23 notitle'
    command = command . ', for [i = 1:words(running)] progress_rows(word(running, i)) every marker_every(runs)::marker_from(stored + i, runs) using ($1 / 1e6):2 with points ls 23 lw 1.3 notitle'
  }
  eval command
  unset label 1
  eval unset_entry(10); eval unset_entry(11); eval unset_entry(12)
}
unset multiplot
