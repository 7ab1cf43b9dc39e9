#!/usr/bin/env bash
# No literal configuration list outside the experiment registry (configs/experiments.mk): the
# readers of the experiments (the Makefile, src/results/, the figure scripts, the scripts make
# runs, tests/check_results.sh) take every list from the registry. A list typed into one of them
# would be a second source of that fact, to drift from the first.
#   tests/no_literal_lists.sh [ROOT]     (ROOT: the repository's root, default .)
# One line per literal list found, FILE:LINE: WHAT, and exit 1; exit 0 when there is none.
# What counts as a list, on one line of code (comment lines are prose, and skipped):
#   - two environment ids of the registry's envs (CartPole-v1 ... Acrobot-v1);
#   - the first words of any list of the registry (its seeds, the grid's axes, figure_n, ...) in
#     a row, separated only by spaces, commas or quotes: "10 20 50", {0.01, 0.1, ...}, 1 2 3;
#   - a run of three or more consecutive whole numbers (a list of seeds: 1 2 3, {6, 7, 8}).
set -uo pipefail
root=${1:-.}
registry=$root/configs/experiments.mk
[[ -f $registry ]] || { echo "no registry $registry" >&2; exit 2; }

# The registry's keys and values, as make reads them (# ends a line's value).
declare -A lists=()
while IFS= read -r line; do
  line=${line%%#*}
  [[ $line == *=* ]] || continue
  key=$(sed 's/^[[:space:]]*//; s/[[:space:]]*$//' <<< "${line%%=*}")
  value=$(sed 's/^[[:space:]]*//; s/[[:space:]]*$//' <<< "${line#*=}")
  lists[$key]=$value
done < "$registry"

# The files that read the experiments (not the registry itself, nor the tests' fixtures).
files=()
for f in "$root"/Makefile "$root"/figures/*.gp "$root"/figures/*.sh "$root"/src/results/*.cpp "$root"/src/results/*.hpp \
         "$root"/tests/check_results.sh "$root"/scripts/* "$root"/paper/blocks.sh; do
  [[ -f $f ]] && files+=("$f")
done

quote() { sed 's/[.[\*^$()+?{|]/\\&/g' <<< "$1"; }
# Between two words of a list: at least one space, quote or comma ("1 5", "1, 5", '1','5'; not "15").
sep="[[:space:]\"',]+"
patterns=() names=()
read -ra envs <<< "${lists[envs]:-}"
for a in "${envs[@]}"; do
  for b in "${envs[@]}"; do
    [[ $a == "$b" ]] && continue
    patterns+=("(^|[^A-Za-z0-9_])$(quote "$a")([^A-Za-z0-9_.-].*|.*[^A-Za-z0-9_])$(quote "$b")([^A-Za-z0-9_.]|-[^v]|$)")
    names+=("two environments of the registry's envs ($a, $b)")
  done
done
for key in "${!lists[@]}"; do
  read -ra w <<< "${lists[$key]}"
  ((${#w[@]} >= 2)) || continue
  [[ $key == envs ]] && continue
  take=3
  ((${#w[@]} < 3)) && take=2
  p="(^|[^A-Za-z0-9_.:-])$(quote "${w[0]}")"
  for ((i = 1; i < take; i++)); do p+="${sep}$(quote "${w[i]}")"; done
  patterns+=("$p([^A-Za-z0-9_.:-]|$)")
  names+=("the registry's $key (${w[*]:0:take} ...)")
done
for ((k = 0; k <= 8; k++)); do
  patterns+=("(^|[^A-Za-z0-9_.-])$k$sep$((k + 1))$sep$((k + 2))([^A-Za-z0-9_.-]|$)")
  names+=("a run of consecutive numbers ($k $((k + 1)) $((k + 2)) ...)")
done

found=0
declare -A seen=()
hits=()  # one line per FILE:LINE, naming the first list found there
# Code lines only: a line whose first word starts a comment (# or //) is prose (blanked, so that
# the line numbers stay the file's). Each file's code goes to a scratch copy under its own index,
# so that one grep per pattern reads them all (one per pattern and file took 25 s of forks).
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
for i in "${!files[@]}"; do
  awk '{ t = $0; sub(/^[[:space:]]+/, "", t) } { print (t ~ /^(#|\/\/)/ ? "" : $0) }' "${files[i]}" > "$scratch/$i"
done
# Patterns in order, so that a line is named by the first list found there.
for k in "${!patterns[@]}"; do
  while IFS=: read -r i number; do
    f=${files[i]}
    [[ -z ${seen[$f:$number]:-} ]] || continue
    seen[$f:$number]=1
    hits+=("${f#"$root"/}:$number: ${names[k]}")
    found=$((found + 1))
  done < <(cd "$scratch" && grep -nHE -- "${patterns[k]}" "${!files[@]}" | cut -d: -f1,2)
done
if ((found > 0)); then
  printf '%s\n' "${hits[@]}" | LC_ALL=C sort -t: -k1,1 -k2,2n
  echo "no_literal_lists: $found literal configuration lists outside $registry (take them from the registry)"
  exit 1
fi
echo "no_literal_lists: no literal configuration list outside $registry (${#files[@]} files)"
