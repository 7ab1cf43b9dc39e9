# The AUTHORS' own code (github.com/riccardodv/MirrorRL, cascade_mirror_rl_fqi.py) run at the
# settings where this package's reproduction disagrees with the paper. Included by the Makefile.
#
#   make authors-code    fetch their code and Gymnasium's source (git clone + checkout of the pinned
#                        commits) into build/third-party/ (needs github.com)
#   make authors-runs    the registry's authors_plan, results/authors/CONFIG/seedK.csv + .provenance;
#                        a stored run is skipped; each runs niced, one thread, checkpointed after
#                        every iteration and resumed by running the same command again; -j2: two at once
#   make authors-pair    ours at their MountainCar n = 10 settings, seeds 1-5 (the grid's seed 1 and four more)
#   make authors-status  how far each planned run is (stored / checkpoint at iteration k / not started)
#                        and, for one in progress, roughly how long it still needs (scripts/authors/time-left)
#   make authors-openblas  Debian's OpenBLAS unpacked into build/openblas; AUTHORS_BLAS then defaults to it
#   make test-authors    tiny runs stopped, killed and resumed against an uninterrupted one
#
# Their code is not part of this package (it has no licence): it is run from AUTHORS_CODE, never
# copied. These settings come from make's command line, e.g.
#   make authors-runs AUTHORS_CODE=/path/to/MirrorRL GYMNASIUM=/path/to/Gymnasium
# GYMNASIUM is the folder that holds gymnasium/ (its pure-Python classic-control environments
# are all that is used). Python: AUTHORS_PYTHON with torch, numpy, pandas (Debian: python3-torch).

AUTHORS_CODE      = build/third-party/MirrorRL
GYMNASIUM         = build/third-party/Gymnasium
AUTHORS_COMMIT    = 0034aa6f9c4753044eb7aa1b6189ec2f1524d969
GYMNASIUM_COMMIT  = 3f0476a8cc224dcce2167cc4b6971ae0f04d5cfc
AUTHORS_CODE_URL  = https://github.com/riccardodv/MirrorRL.git
GYMNASIUM_URL     = https://github.com/Farama-Foundation/Gymnasium.git
AUTHORS_PYTHON    = /usr/bin/python3
# AUTHORS_BLAS: a folder with another libblas.so.3 for torch (LD_LIBRARY_PATH): by default the
# OpenBLAS of `make authors-openblas` once it is there, else empty (the system's BLAS);
# AUTHORS_BLAS= (empty) forces the system's. It changes roundings (and speed), so it is part of a
# checkpoint's tag (a run is resumed only under the BLAS it started with) and of the provenance.
AUTHORS_OPENBLAS  = build/openblas
authors_openblas_lib = $(AUTHORS_OPENBLAS)/usr/lib/x86_64-linux-gnu/openblas-pthread
AUTHORS_BLAS      = $(if $(wildcard $(authors_openblas_lib)/libblas.so.3),$(abspath $(authors_openblas_lib)))
AUTHORS_RESULTS   = results/authors
AUTHORS_LOGS      = build/authors-logs
AUTHORS_NICE      = nice -n 19
# $(call authors_config,ENV,N,ETA,ITERATIONS,SEEDS): runs results/authors/authors-ENV-nN-etaETA/seedK.csv
# with the paper's settings (10 000 samples and 10 000 gradient steps per iteration, batch 64,
# lr 1e-3, replay memory 10 000, gamma 0.99, max_epoch 100), stopped after ITERATIONS iterations
# (a run stopped early is complete at that many rows; its provenance says so).
# Pendulum-v1 is their DiscretePendulum (torques -2, 0, 2).
authors_runs :=
define authors_config
authors_runs += $(foreach s,$5,$(AUTHORS_RESULTS)/authors-$1-n$2-eta$3/seed$s.csv)
$(foreach s,$5,$(eval authors_args_$(AUTHORS_RESULTS)/authors-$1-n$2-eta$3/seed$s.csv := \
  --env $(if $(filter Pendulum-v1,$1),DiscretePendulum,$1) --n $2 --eta $3 --seed $s --max-epoch 100 --iterations $4))
endef
# The plan is the registry's authors_plan, in its order: ENV:N:ETA:ITERATIONS:SEEDS.
authors_plan_fields = $(subst :, ,$1)
authors_plan_call = $(call authors_config,$(word 1,$1),$(word 2,$1),$(word 3,$1),$(word 4,$1),$(subst $(comma), ,$(word 5,$1)))
$(foreach p,$(authors_plan),$(eval $(call authors_plan_call,$(call authors_plan_fields,$p))))

# Ours beside theirs (the registry's authors_pair_*): the grid's MountainCar n = 10 cells at E = 64
# (their 10 000 gradient steps of 64 over 10 000 samples) with the seeds beside the grid's seed 1,
# for the claims' rows A (`make authors-pair`, run by `make reproduce`: 8 runs, their time in
# REPRODUCE.md's cost table).
AUTHORS_PAIR_RUNS = $(foreach x,$(authors_pair_eta),$(foreach s,$(filter-out 1,$(seeds)),\
  $(RESULTS)/runs/sweep/micarl-$(authors_pair_env)-n$(authors_pair_n)-eta$x-E$(paper_e)/seed$s.csv))
.PHONY: authors-pair
authors-pair:
	$(call planned,make authors-pair,$(AUTHORS_PAIR_RUNS))

authors_harness = env OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 $(if $(AUTHORS_BLAS),LD_LIBRARY_PATH='$(AUTHORS_BLAS)') $(AUTHORS_PYTHON) scripts/authors/run.py --code '$(AUTHORS_CODE)' \
  --gymnasium '$(GYMNASIUM)' --authors-commit $(AUTHORS_COMMIT) --gymnasium-commit $(GYMNASIUM_COMMIT)

.PHONY: authors-runs authors-status authors-code authors-openblas test-authors
authors-runs: $(authors_runs)

# One run: its log (appended to by every process of the run) in build/authors-logs/.
$(authors_runs): $(AUTHORS_RESULTS)/%.csv:
	@command -v $(AUTHORS_PYTHON) >/dev/null || { echo "authors-runs: AUTHORS_PYTHON=$(AUTHORS_PYTHON) not found" >&2; exit 2; }
	@mkdir -p $(AUTHORS_LOGS) $(@D)
	@log=$(AUTHORS_LOGS)/$(subst /,-,$*).log; echo "authors-runs: $* starts (log: $$log)"; \
	  $(AUTHORS_NICE) $(authors_harness) --out $@ $(authors_args_$@) \
	    >> $$log 2>&1 || { rc=$$?; grep -v 'grad_steps' $$log | tail -n 5 >&2; \
	    echo "authors-runs: $* failed (exit $$rc); log: $$log" >&2; exit 2; }; \
	  echo "authors-runs: $@ stored"

authors-status:
	@$(foreach r,$(authors_runs),$(authors_harness) --out $r $(authors_args_$r) --status 2>&1 | tail -n 1; \
	  [ -f $r ] || [ ! -f $(r:.csv=.progress) ] || { [ -f $(r:.csv=.checkpoint) ] && \
	    $(AUTHORS_PYTHON) scripts/authors/time-left $(r:.csv=.progress) | sed 's/^[^:]*: /  /' || \
	    echo "  its progress file has no checkpoint beside it (runs in progress keep theirs where they run): make authors-runs starts it over"; };)

# Fetch their code and Gymnasium at the pinned commits (skipped when a checkout at that commit is there).
authors-code:
	@fetch() { dir=$$1; url=$$2; commit=$$3; var=$$4; \
	  if [ -d "$$dir/.git" ] && [ "$$(git -C "$$dir" rev-parse HEAD)" = "$$commit" ]; then echo "authors-code: $$dir is at $$commit"; return 0; fi; \
	  if [ -e "$$dir" ]; then echo "authors-code: $$dir exists and is not a checkout of $$commit; remove it or pass $$var=DIR" >&2; return 2; fi; \
	  mkdir -p "$$(dirname "$$dir")"; rm -rf "$$dir.tmp"; \
	  if git clone --quiet "$$url" "$$dir.tmp" && git -C "$$dir.tmp" checkout --quiet "$$commit"; then mv "$$dir.tmp" "$$dir"; echo "authors-code: $$dir at $$commit"; \
	  else rm -rf "$$dir.tmp"; echo "authors-code: cannot fetch $$url at $$commit (no network?); pass $$var=DIR (a copy at that commit)" >&2; return 2; fi; }; \
	fetch '$(AUTHORS_CODE)' '$(AUTHORS_CODE_URL)' $(AUTHORS_COMMIT) AUTHORS_CODE && \
	fetch '$(GYMNASIUM)' '$(GYMNASIUM_URL)' $(GYMNASIUM_COMMIT) GYMNASIUM

# Debian's OpenBLAS (libopenblas0-pthread), unpacked into build/openblas without installing it (the
# system's BLAS stays as it is); AUTHORS_BLAS then defaults to it. Their stored CartPole
# runs were made with OpenBLAS; here it is 1.6 times faster than the reference BLAS at 320 units.
authors-openblas:
	@d=$(AUTHORS_OPENBLAS); lib=$(authors_openblas_lib); \
	if [ ! -e $$lib/libblas.so.3 ]; then mkdir -p $$d && cd $$d && rm -f libopenblas0-pthread_*.deb && \
	  apt-get download libopenblas0-pthread && dpkg -x libopenblas0-pthread_*.deb . || \
	  { echo "authors-openblas: cannot download libopenblas0-pthread" >&2; exit 2; }; cd - >/dev/null; fi; \
	echo "authors-openblas: $$(cd $$lib && pwd) (the default AUTHORS_BLAS from now on)"

# Given paths (make's command line) are required: missing ones fail the test; otherwise a skip.
AUTHORS_DEBIAN_PACKAGES := python3-torch python3-numpy python3-pandas
test-authors:
	@$(MAKE) --no-print-directory DEBIAN_PACKAGES="$(AUTHORS_DEBIAN_PACKAGES)" deps
	@env $(if $(AUTHORS_BLAS),LD_LIBRARY_PATH='$(AUTHORS_BLAS)') $(AUTHORS_PYTHON) tests/authors/test_authors_runs.py '$(AUTHORS_CODE)' '$(GYMNASIUM)' \
	  $(if $(filter command%,$(origin AUTHORS_CODE) $(origin GYMNASIUM)),--required)
