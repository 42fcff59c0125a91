#!/usr/bin/env bash
# Executes notebooks_export/figures.ipynb on small synthetic experiment rows (every figure's
# experiment, two scenarios each) through notebooks_export/export.sh and checks that the page and
# every figure were written. Usage: notebooks_test.sh SOURCE_DIR
set -euo pipefail
source_dir="$(realpath "$1")"
work="$(mktemp -d /tmp/g2dp_notebooks.XXXXXX)"
trap 'rm -rf "$work"' EXIT
/usr/bin/python3 - "$work/results" <<'PY'
import csv, gzip, os, sys
out = sys.argv[1]
os.makedirs(out)
header = ("variant,suite,seed,scenario_id,scenario_type,mode,planner,status,error,score,"
          "no_at_fault_collisions,drivable_area_compliance,driving_direction_compliance,"
          "making_progress,progress_along_route,ttc_within_bound,speed_limit_compliance,comfort,"
          "min_ttc,ego_progress,expert_progress,max_backward,max_overspeed,collisions,"
          "at_fault_collisions,comfort_violation,planner_ms,wall_s").split(",")
def write(name, variants, modes=("nr",)):
    with gzip.open(os.path.join(out, name + ".csv.gz"), "wt", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        for i, v in enumerate(variants):
            for mode in modes:
                for s in range(3):
                    score = 0.5 + 0.1 * ((i + s) % 4)
                    row = dict.fromkeys(header, "0")
                    row.update(variant=v, suite="tune", seed="0", scenario_id=f"tune_x_{s:04d}",
                               scenario_type="x", mode=mode, planner=v,
                               status="failed" if v == "Log replay" else "ok", error="",
                               score=score, comfort_violation="", min_ttc="inf")
                    for m in ("no_at_fault_collisions", "drivable_area_compliance",
                              "ttc_within_bound", "progress_along_route", "comfort"):
                        row[m] = 1 if (i + s) % 3 else 0
                    w.writerow([row[h] for h in header])
write("guidance_modality", ["None", "Sparse (Oracle)", "Grid"])
write("occupancy_gamma", ["None", "gamma 0", "gamma 0.5", "gamma 1.0"], ("nr", "r"))
write("scale_window", ["None"] + [f"scale {s} window {w}" for s in ("1.0", "5.0") for w in ("[7, 8]", "[6, 8]")], ("r",))
write("footprint_aggregation", ["None", "mean", "max", "top-15"], ("nr", "r"))
write("refinement_dependency", ["None", "None + pdm", "Grid", "Grid + pdm"], ("nr", "r"))
write("main_table", ["G2DP grid", "G2DP unguided", "G2DP grid + pdm", "Log replay"], ("nr", "r"))
PY
G2DP_RESULTS_DIR="$work/results" G2DP_FIGURES_DIR="$work/figures" G2DP_HTML_DIR="$work/html" \
  "$source_dir/notebooks_export/export.sh" >"$work/export.log" 2>&1 || { cat "$work/export.log"; exit 1; }
test -s "$work/html/figures.html" || { echo "no exported page"; exit 1; }
for f in guidance_modality_deltas occupancy_gamma scale_window footprint_aggregation refinement_dependency \
         main_table_deltas; do
  test -s "$work/figures/$f.png" || { echo "figure $f.png missing"; cat "$work/export.log"; exit 1; }
done
if grep -q "Traceback" "$work/html/figures.html"; then echo "a cell raised"; exit 1; fi
echo "notebooks test passed: the page and 6 figures were exported"
