# Figure "grid" (not in the paper): the grid of Sec. 4, one seed (the registry's sweep_seed) of every setting. Per environment
# (rows) a heatmap of MicaRL's final return (its training reward, mean of the last 10 rows) over
# n (vertical) and eta (horizontal), E = 64 (left) and E = 128 (right) on one colour scale per
# environment (its bar at the right of the row, from a round number below the row's lowest cell to
# one above its highest), each cell labelled with its value; the paper's setting framed. Reads
# results/final_seeds.csv (`micarl summarize --final`), its rows of grid_seed only: a cell of the
# grid that is also a configuration of more seeds (the authors' pairs) has a row per seed there,
# and the grid's value is its own run, seed grid_seed. The grid's axes (sweep_n, sweep_eta, sweep_e), the
# paper's E (paper_e) and each environment's best n and eta come from the registry. A cell not
# stored is left white and says "-".
load "figures/common.gp"
band_suffix = ""  # (no band here)
fig_w = 1400; fig_h = 1771
eval terminal("grid", fig_w, fig_h, png_points(fig_w))
# The grid's one seed per cell, the registry's sweep_seed (the Makefile passes it as grid_seed;
# the sweep stores results/runs/sweep/CELL/seedK.csv).
if (!exists("grid_seed")) print "figures/grid.gp: grid_seed not given (make figure-grid passes the registry's sweep_seed)"; exit status 2
# Inches: the frames' left edge, the gap between the E panels, the colour bar's gap, width and
# room for its labels (right of the last panel); the first frame's top, a frame's height, the
# gap between rows.
left = 0.55; gap_x = 0.36; bar_gap = 0.12; bar_width = 0.12; bar_room = 0.5; top = 0.72; height = 1.35; gap_y = 0.6
columns = words(sweep_e)
width = (pdf_width - left - bar_gap - bar_width - bar_room - (columns - 1) * gap_x) / columns
unset key
unset grid
unset xlabel
unset ylabel
set multiplot title sprintf("grid of Sec. 4: final return of seed %d (mean of the last 10 rows)", grid_seed)."\nframed: the paper's setting; one colour scale per environment"
seeds_file = "results/final_seeds.csv"
nn = words(sweep_n); ne = words(sweep_eta)
set xtics () ; do for [j = 1:ne] { set xtics add (word(sweep_eta, j) j) }
set ytics () ; do for [i = 1:nn] { set ytics add (word(sweep_n, i) i) }
unset mxtics
set palette defined (0 "#440154", 1 "#3b528b", 2 "#21918c", 3 "#5ec962", 4 "#fde725")
set style fill solid 1.0 noborder
# A label white on the dark end of the scale, black on the light end.
text_color(x) = (x - cb_low) < 0.45 * (cb_high - cb_low) ? 0xffffff : 0x000000
config(env, n, eta, E) = "sweep/micarl-".env."-n".n."-eta".eta."-E".E
# A row of the grid's cell: its configuration and grid_seed.
is_cell(env, n, eta, E) = strcol("config") eq config(env, n, eta, E) && column("seed") == grid_seed
rows = words(envs)
# The grid's cells stored (grid_seed), for the "-" of the others.
stored_cells = " ".system(sprintf("awk -F, -v ORS=' ' 'NR > 1 && $2 == %d && $1 ~ /^sweep\\// { print $1 }' %s 2>/dev/null", grid_seed, seeds_file))." "
stored(cell) = strstrt(stored_cells, " ".cell." ") > 0
set label 3 "η" at screen at_x(left + (columns * width + (columns - 1) * gap_x) / 2), at_y(top + rows * height + (rows - 1) * gap_y + 0.3) center
do for [e = 1:rows] {
  env = word(envs, e)
  row_top = top + (e - 1) * (height + gap_y)
  # One colour scale per environment: the range of its stored cells (grid_seed) at every E, widened to
  # round numbers (a step of 1, 2 or 5 times a power of ten) so that the bar covers every cell.
  eval y_reset
  stats [*:*][*:*] seeds_file using (strstrt(strcol("config"), "sweep/micarl-".env."-") == 1 && column("seed") == grid_seed ? column("reward") : NaN) nooutput
  if (STATS_records > 0) {
    cb_step = STATS_max > STATS_min ? nice_step(STATS_max - STATS_min, 6) : (STATS_min != 0 ? nice_step(abs(STATS_min), 6) : 1)
    cb_low = cb_step * floor(STATS_min / cb_step); cb_high = cb_step * ceil(STATS_max / cb_step)
    if (cb_high <= cb_low) { cb_high = cb_low + cb_step }
  } else { cb_low = 0; cb_high = 1; cb_step = 0.5 }
  set cbrange [cb_low:cb_high]
  set cbtics cb_step
  set xrange [0.5:ne + 0.5]
  set yrange [0.5:nn + 0.5]
  this_n = word(best_n, e)
  this_eta = word(best_eta, e)
  do for [c = 1:columns] {
    E = word(sweep_e, c)
    set title env.", E = ".E
    if (c == 1) { set label 4 "n" at screen at_x(0.1), at_y(row_top + height / 2) center } else { unset label 4 }
    eval panel(left + (c - 1) * (width + gap_x), row_top, width, height)
    if (c == columns) {
      set colorbox user origin screen at_x(left + columns * width + (columns - 1) * gap_x + bar_gap), at_y(row_top + height) \
        size screen at_x(bar_width), height / fig_h_in(0)
    } else {
      unset colorbox
    }
    unset object
    unset label 1
    # "-" in every cell not stored.
    do for [i = 1:nn] { do for [j = 1:ne] {
      if (stored(config(env, word(sweep_n, i), word(sweep_eta, j), E))) {
        unset label 100 + (i - 1) * ne + j
      } else {
        set label 100 + (i - 1) * ne + j "-" at j, i center
      }
      if (word(sweep_n, i) eq this_n && word(sweep_eta, j) eq this_eta && E eq paper_e) {
        set object rectangle from j - 0.5, i - 0.5 to j + 0.5, i + 0.5 front fs empty border lc rgb "#ff0000" lw 3
      }
    } }
    plot for [i = 1:nn] for [j = 1:ne] seeds_file \
           using (is_cell(env, word(sweep_n, i), word(sweep_eta, j), E) ? j : NaN):(i):(0.5):(0.5):(column("reward")) \
           with boxxyerror fc palette, \
         for [i = 1:nn] for [j = 1:ne] seeds_file \
           using (is_cell(env, word(sweep_n, i), word(sweep_eta, j), E) ? j : NaN):(i):(sprintf("%.0f", column("reward"))):(text_color(column("reward"))) \
           with labels tc rgb variable
    unset label 3
  }
}
unset multiplot
