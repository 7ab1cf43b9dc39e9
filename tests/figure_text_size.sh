#!/usr/bin/env bash
# Every text in the figures' PDFs prints at the article's figure size at least (figures/common.gp:
# pdf_points, 7 pt), and the article includes them at their own width, so that size is the size in
# print:
#   - the reference: one word drawn by common.gp's own PDF terminal at pdf_points; its height
#     (pdftotext -bbox: the font's ascent and descent, the same for every word of one size);
#   - every word of every DIR/*.pdf (default figures/) at least that high;
#   - the article's \textwidth is common.gp's pdf_width, and it includes each figure at \textwidth.
# One line per word too small, FILE: WORD (HEIGHT against REFERENCE), and exit 1; exit 0 when none.
#   tests/figure_text_size.sh [DIR]
set -uo pipefail
dir=${1:-figures}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

gnuplot -e "fmt = 'pdf'; load 'figures/common.gp'; t = terminal('reference', 640, 200, 7); \
            eval t[1:strstrt(t, '; set output') - 1]; set output '$tmp/reference.pdf'; unset border; unset tics; unset key; set label 'Hxg' at 0, 0; \
            plot [-1:1] [-1:1] NaN notitle" || { echo "figure_text_size: gnuplot could not draw the reference" >&2; exit 2; }
height() { awk -F'"' '/<word / { print $8 - $4 }'; }   # yMax - yMin of each word
ref=$(pdftotext -bbox "$tmp/reference.pdf" - | height | head -n 1)
[[ -n $ref ]] || { echo "figure_text_size: no word in the reference PDF" >&2; exit 2; }

status=0
shopt -s nullglob
pdfs=("$dir"/*.pdf)
(( ${#pdfs[@]} )) || { echo "figure_text_size: no PDF in $dir" >&2; exit 2; }
for pdf in "${pdfs[@]}"; do
  small=$(pdftotext -bbox "$pdf" - | awk -F'"' -v ref="$ref" -v f="$pdf" \
    '/<word / { h = $8 - $4; w = $0; sub(/.*">/, "", w); sub(/<\/word>.*/, "", w)
                if (h < 0.99 * ref) printf "%s: %s (%.2f against %.2f)\n", f, w, h, ref }')
  [[ -n $small ]] && { echo "$small"; status=1; }
done

# Printed at their own size: the article's text width is the figures' width.
width=$(awk -F' = ' '$1 == "pdf_width" { print $2 + 0 }' figures/common.gp)
grep -q "textwidth=${width}in" paper/article.tex ||
  { echo "paper/article.tex: its geometry's textwidth is not common.gp's pdf_width (${width}in)"; status=1; }
while IFS= read -r line; do
  [[ $line == *"width=\\textwidth]"* ]] || { echo "paper/article.tex: a figure not included at \\textwidth: $line"; status=1; }
done < <(grep -n 'includegraphics' paper/article.tex)
exit $status
