#!/usr/bin/env bash
# Regenerates the studies' figures under docs/figures and prints their tables
# (markdown, as in docs/validation.md) from the results of scripts/studies.sh
# committed in docs/studies (or another OUT).
# Usage: scripts/studies_figures.sh [OUT]     (default: docs/studies)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh python3-matplotlib python3-numpy
out=${1:-docs/studies}
py=/usr/bin/python3  # Debian's, with numpy and matplotlib (a python3 earlier on PATH may lack them)
figures=docs/figures
"$py" tools/studies_plot.py "$out" "$figures/studies_5000.png" \
  "basic=basic set" "fig12_eb_low=Eb/Ep 0.02" "fig12_eb_high=Eb/Ep 0.2" "fig13_sigma_c=sigma_c 40 MPa" \
  "fig14_sigma_t=sigma_t 3.5 MPa" "fig15_m0_0=m0 0" "fig15_m0_005=m0 0.05" "fig15_w=w 0.1"
"$py" tools/studies_figures.py curves "$out" fig10 "$figures/studies_fig10_5000.png"
"$py" tools/studies_figures.py breakage "$out" fig10 "$figures/studies_breakage_5000.png"
"$py" tools/studies_figures.py pressures "$out" fig16_dense "$figures/studies_fig16_5000.png" 1
"$py" tools/studies_figures.py pressures "$out" fig16_loose "$figures/studies_fig16b_5000.png" 1
"$py" tools/studies_figures.py curves "$out" fig17 "$figures/studies_fig17_5000.png"
"$py" tools/studies_figures.py curves "$out" fig21 "$figures/studies_fig21_5000.png" 200
echo "== envelopes (Figs. 16b, 18, 19b) =="
"$py" tools/studies_figures.py envelopes "$out" "$figures/studies_envelopes_5000.png" \
  "fig16_dense:0:dense, uncemented" "fig16_dense:1:dense, 1 %" "fig16_dense:3:dense, 3 %" \
  "fig19_defects:1:dense, 1 %, defects 0.3" "fig19_defects_05:1:dense, 1 %, defects 0.5" \
  "fig16_loose:0:loose, uncemented" "fig16_loose:1:loose, 1 %" \
  "fig16_loose:3:loose, 3 %"
echo "== critical_state (the host sand to 40 %) =="
"$py" tools/studies_figures.py windows "$out" critical_state
for study in fig10 fig16_dense fig16_loose fig17 fig19_defects fig19_defects_05 fig21; do
  echo "== $study =="
  "$py" tools/studies_figures.py table "$out" "$study"
done
echo "figures written to $figures"
