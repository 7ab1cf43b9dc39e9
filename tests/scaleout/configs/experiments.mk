# The experiment registry of the scale-out and pipeline tests' tiny configurations (the package's
# own is configs/experiments.mk, which says what each key means): a grid of one cell on CartPole-v1
# (n = 10, eta = 0.5, E = 8) and two seeds. The tests name their runs (RUNS=, PAPER_RUNS=).
envs = CartPole-v1
seeds = 1 2
sweep_n = 10
sweep_eta = 0.5
sweep_e = 8
sweep_seed = 1
