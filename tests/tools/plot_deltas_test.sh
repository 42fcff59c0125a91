#!/usr/bin/env bash
# tools/plot_deltas.py on two small rows files that share a variant: the figure is written with
# the chosen variants and suites, a row in both files counts once (the first file's), and a
# variant that no file holds is an error naming it. Usage: plot_deltas_test.sh SOURCE_DIR
set -euo pipefail
source_dir="$(realpath "$1")"
work="$(mktemp -d /tmp/g2dp_plot_deltas.XXXXXX)"
trap 'rm -rf "$work"' EXIT
/usr/bin/python3 - "$work" <<'PY'
import csv, sys
header = "variant,suite,seed,scenario_id,mode,status,score".split(",")
def write(path, rows):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        w.writerows(rows)
rows_a, rows_b = [], []
for s in range(6):
    for suite in ("s1", "s2"):
        rows_a.append(["Base", suite, 0, f"{suite}_{s}", "nr", "ok", 0.5])
        rows_a.append(["A", suite, 0, f"{suite}_{s}", "nr", "ok", 0.6])
        rows_b.append(["Base", suite, 0, f"{suite}_{s}", "nr", "ok", 0.9])  # a repeat: skipped
        rows_b.append(["B", suite, 0, f"{suite}_{s}", "nr", "failed", 0.9])  # failed: scores 0
write(sys.argv[1] + "/a.csv", rows_a)
write(sys.argv[1] + "/b.csv", rows_b)
PY
cd "$work"
/usr/bin/python3 "$source_dir/tools/plot_deltas.py" a.csv b.csv out.png --baseline Base \
  --variants "Base|A|B" --suites s1 > log.txt
grep -q "wrote out.png" log.txt
test -s out.png
if /usr/bin/python3 "$source_dir/tools/plot_deltas.py" a.csv b.csv bad.png --variants "Base|C" \
  2> err.txt; then
  echo "a missing variant was not an error" >&2
  exit 1
fi
grep -q "no rows of variant(s) \['C'\]" err.txt
test ! -e bad.png
# The deltas the figure draws: A - Base = +10, B - Base = -50 (the first file's Base, B failed).
/usr/bin/python3 - "$source_dir/tools" <<'PY'
import sys
sys.path.insert(0, sys.argv[1])
import plot_deltas
df = plot_deltas.read_rows(["a.csv", "b.csv"], ["Base", "A", "B"], ["s1"])
base = df[df.variant == "Base"].set_index("scenario_id")["score"]
assert len(base) == 6 and (base == 0.5).all(), base
b = df[df.variant == "B"].set_index("scenario_id")["score"]
assert (b == 0.0).all(), b
assert set(df.suite) == {"s1"}
PY
echo "plot_deltas: ok"
