# The experiment registry: which configurations make each figure and each claim, the grid's
# axes, each environment's best setting, the seeds and the ablations, written once here.
#
# Read by the Makefile (`include`: each line is a make variable), by `micarl claims` and the
# report (src/results/registry.hpp: the same `key = value` lines, `#` to the end of a line a
# comment, as make reads them) and, through the Makefile, by the figure scripts (figures/*.gp get
# these values as gnuplot variables, figures/stored_means.sh the seeds). No reader holds a list of
# its own: tests/no_literal_lists.sh fails on one. Values are words separated by spaces.
# A configuration is named, never parsed: micarl-ENV-nN-etaX is composed from ENV, N and X here.

# The environments of the paper, in the order of its figures and tables.
envs = CartPole-v1 Acrobot-v1 Pendulum-v1 MountainCar-v0

# The paper's MicaRL setting per environment (Sec. 4): n new units per iteration and eta.
best_n.CartPole-v1 = 10
best_eta.CartPole-v1 = 0.1
best_n.Acrobot-v1 = 50
best_eta.Acrobot-v1 = 1
best_n.Pendulum-v1 = 50
best_eta.Pendulum-v1 = 0.1
best_n.MountainCar-v0 = 50
best_eta.MountainCar-v0 = 0.1

# The paper's five seeds (the figures' means, the ablations), and five more that `make runs` adds
# to the paper's configurations for the claims report's ten-seed verdicts, fixed before any of them
# was run. figure_seeds: how many seeds figure-seeds draws (5, or 10 once stored).
seeds = 1 2 3 4 5
more_seeds = 6 7 8 9 10
figure_seeds = 5

# The paper's baselines: BASELINE-ENV is a configuration of each environment.
baselines = dqn a2c

# Fig. 5 (figure-n, claim C4): MicaRL with these n at each environment's best eta.
figure_n = 10 20 50

# Fig. 3 (figure-zoom): these environments, each panel's y range (low high).
zoom_envs = CartPole-v1 Acrobot-v1 Pendulum-v1
zoom_y.CartPole-v1 = 300 520
zoom_y.Acrobot-v1 = -200 -50
zoom_y.Pendulum-v1 = -600 -100

# The grid of Sec. 4 (`make sweep`, claim C5, figure-grid): every n, eta and E (epochs) on every
# environment, seed 1 each; sweep/micarl-ENV-nN-etaX-EE under results/runs.
sweep_n = 10 20 50
sweep_eta = 0.01 0.1 0.5 1 5
sweep_e = 64 128
# The one seed each cell of the grid is run with (results/runs/sweep/CELL/seedK.csv).
sweep_seed = 1
# The E the paper's own configurations use: a grid cell at it is the paper's run when n and eta are.
paper_e = 64

# The ablation of --precision: bf16 against fp32 products (CONFIG against CONFIG-bf16); with a fan-in, the delta
# head's products only (the fan-in 50 runs of Acrobot, the fan-in that bench times).
precision_configs = micarl-CartPole-v1-n10-eta0.1 micarl-Acrobot-v1-n50-eta1 micarl-Acrobot-v1-n50-eta1-fan50

# The package's own choices against the authors', five seeds each (CONFIG:SUFFIX: CONFIG against
# CONFIG-SUFFIX, the variant that makes the authors' choice). MountainCar first: its runs are the longest.
ablations = micarl-MountainCar-v0-n50-eta0.1:envs1 micarl-CartPole-v1-n10-eta0.1:envs1 micarl-Acrobot-v1-n10-eta1:envs1 micarl-CartPole-v1-n10-eta0.1:scale-s micarl-Acrobot-v1-n10-eta1:scale-s micarl-CartPole-v1-n10-eta0.1:E65

# Ours beside the authors' own code (`make authors-pair`, the claims' rows A): the grid's cells of
# this environment at this n, E = paper_e, with these eta, at every seed of `seeds` (seed 1 is the
# grid's own run; the others are added for the comparison with their five seeds).
authors_pair_env = MountainCar-v0
authors_pair_n = 10
authors_pair_eta = 1 5
# The authors' own code, run here where this package disagrees with the paper (`make authors-runs`,
# scripts/authors/authors.mk): ENV:N:ETA:ITERATIONS:SEEDS (SEEDS joined by commas), each run stored
# as results/authors/authors-ENV-nN-etaETA/seedK.csv. In this order: MountainCar n = 10 at eta 1
# and 5 with the five seeds of their own grid (main() of cascade_mirror_rl_fqi.py); MountainCar at
# the paper's setting, n = 50, eta 0.1, three of them; Acrobot n = 50, eta 1 and their discrete
# Pendulum n = 50, eta 0.1, two seeds, the first 20 iterations. The claims' rows A and the report's
# authors-runs table count the stored seeds against these.
authors_plan = MountainCar-v0:10:1:100:1,11,100,1001,2999 MountainCar-v0:10:5:100:1,11,100,1001,2999 MountainCar-v0:50:0.1:100:1,11,100 Acrobot-v1:50:1:20:1,11 Pendulum-v1:50:0.1:20:1,11
# figure-authors: each seed of the authors' code against each of ours, a panel per OURS:THEIRS
# (OURS a configuration under results/runs/; THEIRS the start of their runs' files under results/,
# THEIRSK.csv for their seed K: results/authors/ for `make authors-runs`, the anchors' CartPole
# runs); the same pairs as the claims' rows A.
authors_figure = sweep/micarl-MountainCar-v0-n10-eta1-E64:authors/authors-MountainCar-v0-n10-eta1/seed sweep/micarl-MountainCar-v0-n10-eta5-E64:authors/authors-MountainCar-v0-n10-eta5/seed micarl-MountainCar-v0-n50-eta0.1:authors/authors-MountainCar-v0-n50-eta0.1/seed micarl-MountainCar-v0-n50-eta0.1-envs1:authors/authors-MountainCar-v0-n50-eta0.1/seed micarl-CartPole-v1-n10-eta0.1:anchors/authors-code/authors-cartpole-n10-eta0.1-seed micarl-Acrobot-v1-n50-eta1:authors/authors-Acrobot-v1-n50-eta1/seed micarl-Pendulum-v1-n50-eta0.1:authors/authors-Pendulum-v1-n50-eta0.1/seed

# The fixed fan-in cascade (Sec. 4's future work, `--fan-in`) against the paper's full cascade:
# each environment's paper setting with a fan-in of one (n) and four (4n) previous blocks, five
# seeds each (`make fan-in`; CONFIG:SUFFIX as for the ablations, with the runs' wall time beside).
fan_in_ablations = micarl-Acrobot-v1-n50-eta1:fan50 micarl-Acrobot-v1-n50-eta1:fan200 micarl-CartPole-v1-n10-eta0.1:fan10 micarl-CartPole-v1-n10-eta0.1:fan40 micarl-Pendulum-v1-n50-eta0.1:fan50 micarl-Pendulum-v1-n50-eta0.1:fan200 micarl-MountainCar-v0-n50-eta0.1:fan50 micarl-MountainCar-v0-n50-eta0.1:fan200
# The longer runs (3M steps, 300 iterations, five seeds) use each environment's better fan-in of
# those comparisons, by a rule fixed before their runs: the fan-in of n (the cheaper) unless its
# comparison with the full cascade makes a difference and that of 4n does not; then 4n (so n's
# comparison decides alone when it makes no difference).
# MountainCar's n = 10 run takes n = 50's choice, in blocks (it has no comparison of its own).
# long_runs.ENV: CONFIG:SUFFIX, the paper's 1M-step run CONFIG beside CONFIG-SUFFIX, its longer run
# (`make long-runs`, figure-long, the claims' rows L); written once the comparisons of ENV are
# complete, and `micarl claims` checks each one against the rule. Empty: not chosen yet.
long_runs.CartPole-v1 = micarl-CartPole-v1-n10-eta0.1:fan10-long
long_runs.Acrobot-v1 = micarl-Acrobot-v1-n50-eta1:fan200-long
long_runs.Pendulum-v1 = micarl-Pendulum-v1-n50-eta0.1:fan50-long
long_runs.MountainCar-v0 = micarl-MountainCar-v0-n50-eta0.1:fan50-long micarl-MountainCar-v0-n10-eta0.1:fan10-long
# What each environment's longer runs are asked (src/results/claims.cpp, long_questions): keeps-500
# (does CartPole stay at 500?), residual (does the Bellman residual that the paper calls
# persistent fall with more iterations, and the return rise?), learns (does MountainCar learn?).
long_asks.CartPole-v1 = keeps-500
long_asks.Acrobot-v1 = residual
long_asks.Pendulum-v1 = residual
long_asks.MountainCar-v0 = learns
