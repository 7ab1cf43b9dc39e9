# Figure "cost" (beyond the paper): seconds per iteration against the iteration, on log-log axes,
# for each environment's paper setting: the full cascade (the paper's) and each fixed fan-in of the
# registry's fan_in_ablations (`--fan-in M`), from the mean of the stored runs' `seconds` column
# (cumulative wall time per row: one iteration, its evaluations included, is the difference of two
# rows). A slope of 2 is acting's quadratic cost; 1 a cost per iteration that grows linearly. Each
# curve's key names the instruction set its runs were built for (their provenance's isa): the
# times of two machines are not like for like (`make bench`'s cost part times both on one). Each
# panel has its own key, one entry a line, between its title and its frame.
load "figures/common.gp"
band_suffix = ""
fig_w = 1600; fig_h = 1580
eval terminal("cost", fig_w, fig_h, png_points(fig_w))
# The instruction set of a configuration's seed-1 build, in a word (as results/claims.md says it).
isa_of(config) = system("awk -F' = ' '$1 == \"isa\" { print ($2 ~ /avx512f/ ? \"AVX-512\" : $2 ~ /avx2/ ? \"AVX2\" : \"portable\"); exit }' results/runs/".config."/seed1.provenance 2>/dev/null")
build_note(config) = isa_of(config) eq "" ? "" : " (".isa_of(config)." build)"
colors = "#1f77b4 #d62728 #2ca02c #9467bd #ff7f0e"
# The configurations of each panel: an environment's paper setting and its fan-in variants
# (the CONFIG:fanM words of fan_pairs whose CONFIG is it).
array panel_configs[words(envs)]
do for [e = 1:words(envs)] {
  best = "micarl-".word(envs, e)."-".word(bests, e)
  panel_configs[e] = best
  do for [p = 1:words(fan_pairs)] {
    if (config_of(word(fan_pairs, p)) eq best) { panel_configs[e] = panel_configs[e]." ".variant_of(word(fan_pairs, p)) }
  }
}
# Two columns of panels. Inches: the frames' left edge, the gap between the columns, the right
# margin; the room above a frame for its title, and for each line of its key; a frame's height, the
# room below it (its tick labels), the first title's top.
left = 0.62; gap_x = 0.78; right = 0.2; title_room = 0.22; key_line = 0.15; height = 1.95; below = 0.3; first = 0.3
columns = 2
width = (pdf_width - left - right - (columns - 1) * gap_x) / columns
rows = (words(envs) + columns - 1) / columns
# Each row's room for keys: as many lines as its panel of the most curves; the tops of its frames.
array key_lines[rows]
array row_top[rows]
do for [r = 1:rows] {
  key_lines[r] = 0
  do for [e = (r - 1) * columns + 1:(r * columns < words(envs) ? r * columns : words(envs))] {
    if (words(panel_configs[e]) > key_lines[r]) { key_lines[r] = words(panel_configs[e]) }
  }
  row_top[r] = (r == 1 ? first : row_top[r - 1] + height + below) + title_room + key_line * key_lines[r] + 0.08
}
set multiplot title "seconds per iteration (mean over the stored seeds): full cascade against a fixed fan-in (log-log)"
set logscale xy
set xrange [1:*]
set xtics 10
set mxtics 10
unset xlabel
unset ylabel
set format y "%g"
set label 1 "iteration" at screen at_x(left + (pdf_width - left - right) / 2), at_y(row_top[rows] + height + 0.34) center
do for [e = 1:words(envs)] {
  best = "micarl-".word(envs, e)."-".word(bests, e)
  configs = panel_configs[e]
  r = (e - 1) / columns + 1
  x0 = left + ((e - 1) % columns) * (width + gap_x)
  if ((e - 1) % columns == 0) {
    set label 4 "seconds per iteration" at screen at_x(0.12), at_y(row_top[r] + height / 2) center rotate by 90
  } else {
    unset label 4
  }
  eval panel(x0, row_top[r], width, height)
  # The title above the key: a label at the top of the panel's room.
  set title ""
  set label 2 best at screen at_x(x0 + width / 2), at_y(row_top[r] - key_line * key_lines[r] - title_room + 0.02) center
  set key at screen at_x(x0), at_y(row_top[r] - 0.06) left bottom vertical Left reverse samplen 3 nobox
  # The difference of the cumulative seconds of two rows (row 1: its own).
  plot for [c = 1:words(configs)] mean(word(configs, c)) \
         using "iteration":(prev = (column("iteration") == 1 ? 0 : prev), d = column("seconds_mean") - prev, prev = column("seconds_mean"), d) \
         with lines lw 2 lc rgb word(colors, c) \
         title (c == 1 ? "full cascade" : "--fan-in ".substr(word(configs, c), strlen(best) + 5, 99)).build_note(word(configs, c)).seeds_note(word(configs, c))
  unset label 1
}
unset multiplot
