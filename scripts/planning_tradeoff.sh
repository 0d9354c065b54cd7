#!/usr/bin/env bash
# Mean Φ against mean deviation for greedy guidance (a sweep of α), the
# look-ahead planners (a sweep of λ_dev) and the offline bound priced at the
# same λ_dev (`compare --bound-tube none`: the whole input known, the exact
# field), on Scene 1, Scene 2 and the batch: runs `guidefield compare` once
# per pair of settings and writes
#   OUT/tradeoff.csv   scenario,method,setting,mean_phi,mean_deviation_m,
#                      reversal_fraction,mean_true_error (empty without a truth)
#   OUT/tradeoff.gp    the gnuplot script, and OUT/tradeoff.png / .svg from it.
# Usage: scripts/planning_tradeoff.sh SCENE_JSON OUT_DIR [WALKS, default 20]
# Takes 1–4 min per setting for 1–4 walks on two cores, about 10 for 20 (7 settings).
# Greedy's α = 11.51 is its default on the reference scene (scaled to the field);
# the chart marks it and the target 0.9 × its Φ, which on another scene are
# just one more setting. A scene where the paper's scenes cannot start has
# the batch only.
set -euo pipefail
usage() { sed -n '2,15p' "$0" | sed 's/^# \{0,1\}//'; }
if [[ "${1:-}" == "-h" || "${1:-}" == "--help" ]]; then usage; exit 0; fi
if [[ $# -lt 2 ]]; then usage >&2; exit 2; fi
scene=$1
out=$2
walks=${3:-20}
cli="$(dirname "$0")/../build/bin/guidefield"
[[ -x "$cli" ]] || { echo "planning_tradeoff: $cli not built (run scripts/build.sh)" >&2; exit 1; }
[[ -f "$scene" ]] || { echo "planning_tradeoff: $scene: no such scene file" >&2; exit 1; }
mkdir -p "$out"
# Greedy's default α is scaled to the field (11.5 on the reference scene),
# the planners' default λ_dev is 0.033: the middle pair.
alphas=(2.5 5 8 11.51 20 40 80)
lambdas=(0.2 0.1 0.06 0.033 0.02 0.01 0.005)
csv="$out/tradeoff.csv.part"
echo "scenario,method,setting,mean_phi,mean_deviation_m,reversal_fraction,mean_true_error" > "$csv"
for i in "${!alphas[@]}"; do
  a=${alphas[$i]}
  l=${lambdas[$i]}
  echo "planning_tradeoff: alpha $a, lambda_dev $l ($((i + 1))/${#alphas[@]})" >&2
  "$cli" compare --scene "$scene" --walks "$walks" --alpha "$a" --lambda-dev "$l" --bound-tube none \
    --out "$out/run_$i" > "$out/run_$i.log"
  python3 - "$out/run_$i/summary.json" "$a" "$l" >> "$csv" <<'PY'
import json, sys
summary = json.load(open(sys.argv[1]))
for scenario in ("scene1", "scene2", "batch"):
    if scenario not in summary:
        continue  # the paper's scenes start outside this scene
    for method, setting in (("none", "-"), ("greedy", "alpha=" + sys.argv[2]),
                            ("planned-ceres", "lambda_dev=" + sys.argv[3]),
                            ("planned-sampling", "lambda_dev=" + sys.argv[3]),
                            ("offline", "lambda_dev=" + sys.argv[3])):
        c = summary[scenario][method]
        te = c.get("mean_true_error")
        te = "" if te is None else f"{te:.6f}"
        print(f"{scenario},{method},{setting},{c['mean_phi']:.6f},{c['mean_deviation_m']:.6f},{c['reversal_fraction']:.4f},{te}")
PY
done
mv "$csv" "$out/tradeoff.csv"
{
echo '# Re-plot with: gnuplot tradeoff.gp (reads tradeoff.csv beside it)'
echo "walks = \"$walks\""
cat <<'GP'
set datafile separator ","
set key inside top right noenhanced font ",8" spacing 0.9
set grid
set xrange [0:*]
set xlabel "mean deviation from the visitor's own walk (m)"
set ylabel "mean Phi of the rendered view"
do for [fmt in "pngcairo svg"] {
  if (fmt eq "svg") { set terminal svg size 1500,500 dynamic background rgb "white" noenhanced; set output "tradeoff.svg" } \
  else { set terminal pngcairo size 1500,500 noenhanced; set output "tradeoff.png" }
  set multiplot layout 1,3
  do for [s in "scene1 scene2 batch"] {
    set title (s eq "batch" ? "batch (".walks." walks)" : s)
    plot "< grep '^".s.",greedy,' tradeoff.csv" using 5:4 with linespoints pt 7 lc rgb "#d62728" title "greedy, alpha 2.5..80", \
         "< grep '^".s.",planned-ceres,' tradeoff.csv" using 5:4 with linespoints pt 5 lc rgb "#1f77b4" title "planned-ceres, lambda_dev 0.2..0.005", \
         "< grep '^".s.",planned-sampling,' tradeoff.csv" using 5:4 with linespoints pt 9 lc rgb "#2ca02c" title "planned-sampling", \
         "< grep '^".s.",offline,' tradeoff.csv" using 5:4 with linespoints pt 13 dt 2 lc rgb "#9467bd" title "offline bound, priced", \
         "< grep '^".s.",greedy,alpha=11.51' tradeoff.csv" using 5:4 with points pt 6 ps 3 lc rgb "#d62728" title "greedy default", \
         "< grep '^".s.",greedy,alpha=11.51' tradeoff.csv" using 5:($4*0.9) with points pt 2 ps 2 lc rgb "#d62728" title "target: 0.9 x greedy default", \
         "< grep '^".s.",none,' tradeoff.csv | head -1" using 5:4 with points pt 3 ps 2 lc rgb "black" title "none"
  }
  unset multiplot
}
GP
} > "$out/tradeoff.gp"
if command -v gnuplot > /dev/null; then
  (cd "$out" && gnuplot tradeoff.gp)
  echo "wrote $out/tradeoff.csv, tradeoff.gp, tradeoff.png, tradeoff.svg"
else
  echo "wrote $out/tradeoff.csv, tradeoff.gp (gnuplot not found: no pictures)"
fi
