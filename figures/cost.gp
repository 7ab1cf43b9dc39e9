# Figure "cost" (beyond the paper): seconds per iteration against the iteration, on log-log axes,
# for each environment's paper setting: the full cascade (the paper's) and each fixed fan-in of the
# registry's fan_in_ablations (`--fan-in M`), from the mean of the stored runs' `seconds` column
# (cumulative wall time per row: one iteration, its evaluations included, is the difference of two
# rows). A slope of 2 is acting's quadratic cost; 1 a cost per iteration that grows linearly. Each
# curve's key names the instruction set its runs were built for (their provenance's isa): the
# times of two machines are not like for like (`make bench`'s cost part times both on one).
load "figures/common.gp"
band_suffix = ""
eval terminal("cost", 1600, 1300, 10)
set multiplot layout 2,2 title "seconds per iteration (mean over the stored seeds): full cascade against a fixed fan-in (log-log)" scale 1,0.97
set logscale xy
set xrange [1:*]
set xlabel "iteration"
set ylabel "seconds per iteration"
set format y "%g"
# The instruction set of a configuration's seed-1 build, in a word (as results/claims.md says it).
isa_of(config) = system("awk -F' = ' '$1 == \"isa\" { print ($2 ~ /avx512f/ ? \"AVX-512\" : $2 ~ /avx2/ ? \"AVX2\" : \"portable\"); exit }' results/runs/".config."/seed1.provenance 2>/dev/null")
build_note(config) = isa_of(config) eq "" ? "" : " (".isa_of(config)." build)"
# The fan-in pairs of this environment's paper setting: CONFIG:fanM words whose CONFIG is it.
colors = "#1f77b4 #d62728 #2ca02c #9467bd #ff7f0e"
do for [e = 1:words(envs)] {
  best = "micarl-".word(envs, e)."-".word(bests, e)
  set title best
  variants = ""
  do for [p = 1:words(fan_pairs)] {
    if (config_of(word(fan_pairs, p)) eq best) { variants = variants." ".variant_of(word(fan_pairs, p)) }
  }
  configs = best.variants
  # The difference of the cumulative seconds of two rows (row 1: its own).
  plot for [c = 1:words(configs)] mean(word(configs, c)) \
         using "iteration":(prev = (column("iteration") == 1 ? 0 : prev), d = column("seconds_mean") - prev, prev = column("seconds_mean"), d) \
         with lines lw 2 lc rgb word(colors, c) \
         title (c == 1 ? "full cascade" : "--fan-in ".substr(word(configs, c), strlen(best) + 5, 99)).build_note(word(configs, c)).seeds_note(word(configs, c))
}
unset multiplot
