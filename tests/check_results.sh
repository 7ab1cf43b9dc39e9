#!/usr/bin/env bash
# `make check-results`: proof that the stored results come from this code. Stored runs are run
# again by this binary, into a scratch folder, and compared with what is stored, every stored
# column but `seconds`, byte for byte: one line per run, `same` or `differs from row K`, and exit 1 on
# any difference.
#   [RESULTS_DIR=results] tests/check_results.sh MICARL [--write-provenance | --remake] [sample | all | RESULT[:ROWS]...]
# `sample` (the default) is a cheap sample: every A2C run, one DQN run, MicaRL CartPole n = 10 seed 1, and the
# first iterations of one n = 50 run (compared row by row with the stored rows), or, when this binary's
# instruction set made none of them, the quickest run of each kind that it made; `all`: every
# stored run, in full (hours); RESULT:ROWS checks those files (the first ROWS rows only). A run whose provenance names another instruction set than this
# binary's is skipped with a note: byte equality is not expected across instruction sets (the
# compiler vectorises differently), so it proves nothing either way. --write-provenance (make
# provenance): a run compared in full and found the same, with no provenance file beside it or one
# that names a build with uncommitted changes, gets the re-run's, marked as such.
set -uo pipefail
results=${RESULTS_DIR:-results}  # where `sample` and `all` find the stored runs (make passes RESULTS)
micarl=$1
shift
[[ $# -gt 0 ]] || set -- sample
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
# What decides the arithmetic: the compiler and the vector extensions it compiled for, from the
# `isa` line. Not the -march name: GCC 12 resolves -march=native to "znver3" on a Zen 3 and on a
# Zen 5 alike, and only the second has AVX-512 (and so the AVX-512 kernels). Older provenance files
# list only these extensions in their isa line, newer ones every extension: the comparison keeps
# these, in one fixed order: older files list them in another (avx2+fma, not fma+avx2), and the
# order says nothing about the arithmetic. A file without an isa line falls back on its march.
target_of() { awk -F' = ' '$1 == "compiler" { c = $2 } $1 == "march" { m = $2 } $1 == "isa" { i = $2 }
  END { if (i == "") { print m " (" c ")"; exit }
        n = split(i, ext, "+"); t = ext[1]
        for (k = 2; k <= n; k++) has[ext[k]] = 1
        split("sse4.2 fma avx2 avx512f avx512vl avx512bw avx512dq avx512bf16", kept, " ")
        for (k = 1; k in kept; k++) if (kept[k] in has) t = t "+" kept[k]
        print t " (" c ")" }'; }
binary_target=$("$micarl" build-info | target_of)
same=0 differ=0 skipped=0

# The columns compared: the stored file's, less `seconds` (wall time differs on every run). A run
# stored before a column existed (eval_end) is compared on the columns it has: the new column
# comes from its own random streams and changes none of the others.
compared_columns() {
  head -n 1 "$1" | tr ',' '\n' | grep -vx seconds | paste -sd, -
}

# The columns $1 (comma-separated names) of file $2, by name, its first $3 rows only when given;
# exit 1 naming a column the file lacks.
project() {
  awk -F, -v names="$1" -v rows="${3:-0}" 'BEGIN { n = split(names, want, ",") }
    NR == 1 { for (i = 1; i <= NF; i++) at[$i] = i
              for (k = 1; k <= n; k++) if (!(want[k] in at)) { print "no column " want[k] > "/dev/stderr"; exit 1 } }
    rows > 0 && NR > rows + 1 { exit }
    { line = ""; for (k = 1; k <= n; k++) line = line (k > 1 ? "," : "") $(at[want[k]]); print line }' "$2"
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

# The algorithm of RESULT: its settings record's `algo`, or (no record) its command's --print-settings.
algo_of() {
  local settings=${1%.csv}.settings
  # shellcheck disable=SC2046
  { if [[ -f $settings ]]; then cat "$settings"; else "$micarl" $(command_of "$1") --print-settings; fi; } |
    awk -F= '$1 == "algo" { print $2 }'
}

# --remake: RESULT, found the same in every column it has, is replaced by its re-run, which has
# the columns added since it was stored (eval_end). The re-run goes to build/remake/RESULT, where
# it resumes from its checkpoint when interrupted; the stored files are replaced only at the end,
# the result first, then its provenance, which says what was compared.
install_remade() {
  local result=$1 new=$2 provenance=${1%.csv}.provenance
  local partial="$provenance.partial.$$"
  { echo "# Remade to add the columns that results files gained after this run was first stored"
    echo "# ($(comm -13 <(head -n 1 "$result" | tr ',' '\n' | sort) <(head -n 1 "$new" | tr ',' '\n' | sort) | paste -sd' ' -))."
    echo "# Every column it had, but seconds, came back byte for byte (tests/check_results.sh --remake);"
    echo "# what follows is the re-run's provenance."
    echo "remade_from_source_commit = $(awk -F' = ' '$1 == "source_commit" { print $2 }' "$provenance" 2>/dev/null)"
    echo "remade_from_wall_seconds = $(awk -F' = ' '$1 == "wall_seconds" { print $2 }' "$provenance" 2>/dev/null)"
    grep -v '^#' "${new%.csv}.provenance"; } > "$partial" || { rm -f "$partial"; return 1; }
  mv "$new" "$result" && mv "$partial" "$provenance" && rm -f "${new%.csv}.provenance"
}

# check RESULT [ROWS]: run it again (its first ROWS iterations only, when given) and compare.
check() {
  local result=$1 rows=${2:-} provenance=${1%.csv}.provenance limit="" stored_target out=$scratch/run.csv
  if [[ -f $provenance ]]; then
    stored_target=$(target_of < "$provenance")
    if [[ $stored_target != "$binary_target" ]]; then
      echo "$result: skipped (stored by a binary for $stored_target; this one is for $binary_target, so equal bytes are not expected)"
      skipped=$((skipped + 1))
      return
    fi
  fi
  # The first ROWS rows: MicaRL's first ROWS iterations, a baseline's first ROWS x 10 000 steps
  # (the algorithm from the run's settings record, RESULT.settings, or its command's when it has none).
  if [[ -n $rows ]]; then
    if [[ $(algo_of "$result") == micarl ]]; then limit="--iterations $rows"; else limit="--steps $((rows * 10000))"; fi
  fi
  local run_options="--quiet" log=$scratch/err
  if [[ -n $remake ]]; then
    out=build/remake/$result
    mkdir -p "$(dirname "$out")"
    run_options="--stop-with-parent --restart-stale-checkpoint"  # resumes from its checkpoint
    log=/dev/stderr  # its progress lines
    echo "the run failed (see above)" > "$scratch/err"
  fi
  # shellcheck disable=SC2046
  if ! "$micarl" $(command_of "$result") $limit $run_options --out "$out" 2>> "$log"; then
    echo "$result: differs (the run failed: $(tail -n 1 "$scratch/err"))"
    differ=$((differ + 1))
    return
  fi
  local columns
  columns=$(compared_columns "$result")
  project "$columns" "$result" "$rows" > "$scratch/stored"
  if ! project "$columns" "$out" > "$scratch/new" 2> "$scratch/err"; then
    echo "$result: differs in its header ($(cat "$scratch/err"))"
    differ=$((differ + 1))
    return
  fi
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
    if [[ -n $remake && -z $rows ]]; then
      if [[ $(head -n 1 "$out") == "$(head -n 1 "$result")" ]]; then
        echo "$result: nothing to add (it has every column already)"
        rm -f "$out" "${out%.csv}.provenance"
      elif install_remade "$result" "$out"; then
        echo "$result: remade with its new columns ($(head -n 1 "$result" | awk -F, '{ print $NF }'))"
      else
        echo "$result: the re-run is the same, but storing it failed"
        differ=$((differ + 1))
      fi
    fi
  else
    [[ -n $remake ]] && echo "$result: kept as it was; the re-run that differs is $out"
    if ((line == 1)); then echo "$result: differs in its header"; else echo "$result: differs from row $((line - 1))"; fi
    differ=$((differ + 1))
  fi
  rm -f "$scratch/run.csv" "$scratch/run.provenance"
}

write_provenance="" remake=""
if [[ $1 == --write-provenance ]]; then
  write_provenance=1
  shift
elif [[ $1 == --remake ]]; then
  remake=1
  shift
fi
if [[ $1 == all ]]; then
  while read -r result; do check "$result"; done < <(find "$results/runs" -name 'seed*.csv' | LC_ALL=C sort)
elif [[ $1 == sample ]]; then
  for result in "$results"/runs/a2c-*/seed*.csv "$results"/runs/dqn-CartPole-v1/seed1.csv \
                "$results"/runs/micarl-CartPole-v1-n10-eta0.1/seed1.csv; do
    [[ -f $result ]] && check "$result"
  done
  [[ -f $results/runs/micarl-Acrobot-v1-n50-eta1/seed1.csv ]] && check "$results"/runs/micarl-Acrobot-v1-n50-eta1/seed1.csv 10
  # A binary for an instruction set that made none of the sample (each one skipped) proves nothing
  # with it: it runs instead the quickest stored run (by its provenance's wall time) that its own set
  # made, of each kind: an algorithm (the settings record's algo) and, for MicaRL, the full cascade
  # or a fixed fan-in (a record without a fan-in line is older than the switch: the full cascade).
  if ((same + differ == 0)); then
    while read -r result; do check "$result"; done < <(
      for provenance in "$results"/runs/*/seed*.provenance "$results"/runs/sweep/*/seed*.provenance; do
        result=${provenance%.provenance}.csv settings=${provenance%.provenance}.settings
        [[ -f $result && -f $settings && $(target_of < "$provenance") == "$binary_target" ]] || continue
        kind=$(awk -F= '$1 == "algo" { a = $2 } $1 == "fan-in" { f = $2 }
                        END { print a (a == "micarl" ? (f == "" || f == "all" ? "-full" : "-fixed") : "") }' "$settings")
        echo "$kind $(awk -F' = ' '$1 == "wall_seconds" { print $2 }' "$provenance") $result"
      done | sort -k1,1 -k2,2g | awk '!seen[$1]++ { print $3 }')
  fi
else
  for spec in "$@"; do
    if [[ $spec == *:* ]]; then check "${spec%:*}" "${spec##*:}"; else check "$spec"; fi
  done
fi
echo "check-results: $same same, $differ differ, $skipped skipped"
((differ == 0))
