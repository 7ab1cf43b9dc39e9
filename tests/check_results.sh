#!/usr/bin/env bash
# `make check-results`: proof that the stored results come from this code. Stored runs are run
# again by this binary, into a scratch folder, and compared with what is stored, every column
# but `seconds`, byte for byte: one line per run, `same` or `differs from row K`, and exit 1 on
# any difference.
#   tests/check_results.sh MICARL [--write-provenance] [sample | all | RESULT[:ROWS]...]
# `sample` (the default) is a cheap sample: every A2C run, one DQN run, MicaRL CartPole n = 10 seed 1, and the
# first iterations of one n = 50 run (compared row by row with the stored rows); `all`: every
# stored run, in full (hours); RESULT:ROWS checks those files (the first ROWS rows only). A run whose provenance names another instruction set than this
# binary's is skipped with a note: byte equality is not expected across instruction sets (the
# compiler vectorises differently), so it proves nothing either way. --write-provenance (make
# provenance): a run compared in full and found the same, with no provenance file beside it or one
# that names a build with uncommitted changes, gets the re-run's, marked as such.
set -uo pipefail
micarl=$1
shift
[[ $# -gt 0 ]] || set -- sample
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
# What decides the arithmetic: the compiler and the target it compiled for (-march, as the
# compiler resolved it: "znver3" for -march=native on this machine, "x86-64-v3" for ARCH=...).
target_of() { awk -F' = ' '$1 == "compiler" { c = $2 } $1 == "march" { m = $2 } END { print m " (" c ")" }'; }
binary_target=$("$micarl" build-info | target_of)
same=0 differ=0 skipped=0

# The stored rows without the `seconds` column (wall time differs on every run), the first
# $2 rows only when given.
without_seconds() {
  awk -F, -v rows="${2:-0}" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "seconds") drop = i }
    rows > 0 && NR > rows + 1 { exit }
    { line = ""; for (i = 1; i <= NF; i++) if (i != drop) line = line (line == "" ? "" : ",") $i; print line }' "$1"
}

# The first line where two files differ (line 1 is the header), or nothing when they are equal.
first_difference() {
  awk 'NR == FNR { line[FNR] = $0; n = FNR; next }
       { if (FNR > n || line[FNR] != $0) { print FNR; found = 1; exit } m = FNR }
       END { if (!found && m < n) print m + 1 }' "$1" "$2"
}

# The command line that made RESULT = DIR/runs/NAME/seedK.csv: the Makefile's run rule's own
# arguments (make print-train-args, outside the calling make's jobserver), with DIR as the results
# folder and $CONFIG_DIR (default configs) as the configurations' (the Makefile passes its own).
command_of() {
  echo "train $(MAKEFLAGS= MFLAGS= make -s --no-print-directory print-train-args RESULTS="${1%%/runs/*}" CONFIG_DIR="${CONFIG_DIR:-configs}" RUN="$1")"
}

# check RESULT [ROWS]: run it again (its first ROWS iterations only, when given) and compare.
check() {
  local result=$1 rows=${2:-} provenance=${1%.csv}.provenance limit="" stored_target
  if [[ -f $provenance ]]; then
    stored_target=$(target_of < "$provenance")
    if [[ $stored_target != "$binary_target" ]]; then
      echo "$result: skipped (stored by a binary for $stored_target; this one is for $binary_target, so equal bytes are not expected)"
      skipped=$((skipped + 1))
      return
    fi
  fi
  # The first ROWS rows: MicaRL's first ROWS iterations, a baseline's first ROWS x 10 000 steps.
  if [[ -n $rows ]]; then
    if [[ $(basename "$(dirname "$result")") == micarl-* ]]; then limit="--iterations $rows"; else limit="--steps $((rows * 10000))"; fi
  fi
  # shellcheck disable=SC2046
  if ! "$micarl" $(command_of "$result") $limit --quiet --out "$scratch/run.csv" 2> "$scratch/err"; then
    echo "$result: differs (the run failed: $(tail -n 1 "$scratch/err"))"
    differ=$((differ + 1))
    return
  fi
  without_seconds "$result" "$rows" > "$scratch/stored"
  without_seconds "$scratch/run.csv" > "$scratch/new"
  local line
  line=$(first_difference "$scratch/stored" "$scratch/new")
  if [[ -z $line ]]; then
    echo "$result: same${rows:+ (its first $rows rows)}"
    same=$((same + 1))
    if [[ -n $write_provenance && -z $rows ]] && ! grep -qs '^source_uncommitted_changes = no' "$provenance"; then
      { if [[ -f $provenance ]]; then
          echo "# This result was first made by a build with uncommitted changes (source_sha256 $(awk -F' = ' '$1 == "source_sha256" { print $2 }' "$provenance"))."
        else
          echo "# This result was stored before provenance files existed."
        fi
        echo "# make provenance ran it again with the binary below and got the same bytes (every column but"
        echo "# seconds): what follows is that re-run's."
        echo "stored_as = $result"
        grep -v '^#' "$scratch/run.provenance"; } > "$provenance.partial.tmp" && mv "$provenance.partial.tmp" "$provenance"
      echo "$provenance: written"
    fi
  else
    if ((line == 1)); then echo "$result: differs in its header"; else echo "$result: differs from row $((line - 1))"; fi
    differ=$((differ + 1))
  fi
  rm -f "$scratch/run.csv" "$scratch/run.provenance"
}

write_provenance=""
if [[ $1 == --write-provenance ]]; then
  write_provenance=1
  shift
fi
if [[ $1 == all ]]; then
  while read -r result; do check "$result"; done < <(find results/runs -name 'seed*.csv' | LC_ALL=C sort)
elif [[ $1 == sample ]]; then
  for result in results/runs/a2c-*/seed*.csv results/runs/dqn-CartPole-v1/seed1.csv \
                results/runs/micarl-CartPole-v1-n10-eta0.1/seed1.csv; do
    [[ -f $result ]] && check "$result"
  done
  [[ -f results/runs/micarl-Acrobot-v1-n50-eta1/seed1.csv ]] && check results/runs/micarl-Acrobot-v1-n50-eta1/seed1.csv 10
else
  for spec in "$@"; do
    if [[ $spec == *:* ]]; then check "${spec%:*}" "${spec##*:}"; else check "$spec"; fi
  done
fi
echo "check-results: $same same, $differ differ, $skipped skipped"
((differ == 0))
