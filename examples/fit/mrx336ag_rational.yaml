# Yield stress of LORD MRX-336AG vs field, rational law of the seed paper
# (physics-spec §2.9). The data give tau_y against flux density B; the B-H
# curve of the same datasheet maps B to H (monotone interpolation).
# Data: data/mrx336ag_*.csv (see their "# source:" lines).
fit: 1
name: LORD MRX-336AG (rational law, fitted)
data:
  file: data/mrx336ag_tau_y_vs_B.csv
  columns: {flux_density: B_T, yield_stress: tau_y_kPa}
  units: {flux_density: T, yield_stress: kPa}
bh_curve:
  file: data/mrx336ag_B_vs_H.csv
  columns: {field: H_A_per_m, flux_density: B_T}
  units: {field: A/m, flux_density: T}
model: {yield_stress: rational, constitutive: none}
file: mrx336ag_rational.yaml
