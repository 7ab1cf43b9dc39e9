# Figure "authors" (not in the paper): each seed of the authors' own code, run on this machine
# (`make authors-runs`; CartPole's are the anchors' runs of their code), against each of ours, one
# panel per pair of the registry's authors_figure (OURS:THEIRS, the pairs of the claims' rows A).
# The curve is MicaRL's training reward, the one their code logs. Their runs are drawn only once
# stored; a run still in progress is not (the authors-runs table of REPRODUCE.md says how far it
# is). Ours: seeds 1 to `paper_seeds`; theirs: every run of theirs stored there.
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
columns = 3
set multiplot layout (words(pairs) + columns - 1) / columns,columns title "each seed's training reward: ours (blue, seeds 1-5) against the authors' code run here (red, their seeds; in progress: not drawn)" scale 1,0.96
set key outside top center horizontal samplen 2 nobox
# A margin above and below the data: curves that stay at an extreme (MountainCar's -200) stay visible.
set offsets 0, 0, graph 0.04, graph 0.04
set xlabel "environment steps (millions)"
do for [p = 1:words(pairs)] {
  pair = word(pairs, p)
  files = theirs(pair)
  stored = words(files)
  set title sprintf("%s\ntheirs: %d run%s stored", short_name(config_of(pair)), stored, stored == 1 ? "" : "s") noenhanced
  set ylabel ((p - 1) % columns == 0 ? "training reward" : "")
  plot for [k = 1:paper_seeds] ours(pair, k) using (million_steps(0)):"reward" with lines lw 1 lc rgb "#1f77b4" title (k == 1 ? "ours" : ""), \
       for [f in files] f using (million_steps(0)):"reward" with lines lw 2.2 dt 2 lc rgb "#d62728" title (f eq word(files, 1) ? "theirs" : "")
}
unset multiplot
