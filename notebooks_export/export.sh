#!/usr/bin/env bash
# Executes notebooks_export/figures.ipynb on the committed experiment rows and exports it: the
# executed page as html/figures.html and each figure as figures/<name>.png. Installs Debian's
# notebook packages when missing. G2DP_RESULTS_DIR / G2DP_FIGURES_DIR / G2DP_HTML_DIR point it at
# other folders (the test runs it on small rows). Debian's python3 (/usr/bin) runs it, whatever
# python3 comes first on PATH.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
need=()
for p in python3-nbconvert python3-matplotlib python3-pandas python3-ipykernel; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || need+=("$p")
done
if [ ${#need[@]} -gt 0 ]; then
  sudo_cmd=(); [ "$(id -u)" -ne 0 ] && sudo_cmd=(sudo)
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${need[@]}"
fi
results="$(realpath "${G2DP_RESULTS_DIR:-$here/../experiments/results}")"
figures="$(realpath -m "${G2DP_FIGURES_DIR:-$here/figures}")"
html="$(realpath -m "${G2DP_HTML_DIR:-$here/html}")"
mkdir -p "$figures" "$html"
cd "$here"
G2DP_RESULTS_DIR="$results" G2DP_FIGURES_DIR="$figures" MPLBACKEND=Agg \
  /usr/bin/python3 -m nbconvert --to html --execute --ExecutePreprocessor.timeout=600 \
  --output-dir "$html" --output figures figures.ipynb
echo "notebooks_export: $html/figures.html, figures in $figures"
