#!/usr/bin/env bash
# Every experiment table embedded in README.md and docs/*.md (a `<!-- experiment: NAME -->` block)
# equals what `g2dp experiment report` gives from the committed rows
# (experiments/results/NAME.csv.gz), and the reproduce_cost block what `g2dp experiment cost`
# gives from them: no table is typed by hand or left stale.
# Usage: doc_tables_test.sh G2DP_BINARY (run from the repository root)
set -euo pipefail
g2dp="$(realpath "$1")"
checked=0
failed=0
for doc in README.md docs/*.md; do
  for name in $(grep -o '<!-- experiment: [a-z0-9_]* -->' "$doc" | sed 's/<!-- experiment: \(.*\) -->/\1/'); do
    if [ "$name" = reproduce_cost ]; then  # not an experiment: what every experiment's rows took
      if "$g2dp" experiment cost --check "$doc"; then
        checked=$((checked + 1))
      else
        failed=$((failed + 1))
      fi
      continue
    fi
    if "$g2dp" experiment report "experiments/ablations/$name.yaml" \
         --rows "experiments/results/$name.csv.gz" --check "$doc"; then
      checked=$((checked + 1))
    else
      failed=$((failed + 1))
    fi
  done
done
echo "doc tables: $checked match their committed rows, $failed differ"
[ "$failed" -eq 0 ]
