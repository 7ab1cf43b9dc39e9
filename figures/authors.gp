# Figure "authors" (not in the paper): each seed of the authors' own code, run on this machine
# (`make authors-runs`; CartPole's are the anchors' runs of their code), against each of ours, one
# panel per pair of the registry's authors_figure (OURS:THEIRS, the pairs of the claims' rows A).
# The curve is MicaRL's training reward, the one their code logs. Ours: seeds 1 to `paper_seeds`;
# theirs: every run of theirs stored there and, lighter, each run in progress as far as it has
# come (a run that keeps no progress file, not at all; the authors-runs table of REPRODUCE.md
# says how far each is).
load "figures/common.gp"
band_suffix = ""  # (no band here)
eval terminal("authors", 1800, 1500, 11)
pairs = authors_figure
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
columns = 3
set multiplot layout (words(pairs) + columns - 1) / columns,columns title "each seed's training reward: ours (blue, seeds 1-5) against the authors' code run here (red, their seeds; light red: a run in progress so far)" scale 1,0.96
set key outside top center horizontal samplen 2 nobox
# A margin above and below the data: curves that stay at an extreme (MountainCar's -200) stay visible.
set offsets 0, 0, graph 0.04, graph 0.04
set xlabel "environment steps (millions)"
do for [p = 1:words(pairs)] {
  pair = word(pairs, p)
  files = theirs(pair)
  stored = words(files)
  running = in_progress(pair)
  set title sprintf("%s\ntheirs: %d run%s stored%s", short_name(config_of(pair)), stored, stored == 1 ? "" : "s", \
                    words(running) ? sprintf(", %d in progress", words(running)) : "") noenhanced
  set ylabel ((p - 1) % columns == 0 ? "training reward" : "")
  # (gnuplot evaluates an empty `for` once: the clauses of theirs are added only when there is one)
  command = 'plot for [k = 1:paper_seeds] ours(pair, k) using (million_steps(0)):"reward" with lines lw 1 lc rgb "#1f77b4" title (k == 1 ? "ours" : "")'
  if (words(files) > 0) {
    command = command . ', for [i = 1:words(files)] word(files, i) using (million_steps(0)):"reward" with lines lw 2.2 dt 2 lc rgb "#d62728" title (i == 1 ? "theirs" : "")'
  }
  if (words(running) > 0) {
    command = command . ', for [i = 1:words(running)] progress_rows(word(running, i)) using ($1 / 1e6):2 with lines lw 2.2 dt 3 lc rgb "#ff9896" title (i == 1 ? "theirs, so far" : "")'
  }
  eval command
}
unset multiplot
