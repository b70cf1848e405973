# Model selection on the sam.31 flow curves (Saberi et al. 2021): the
# bilinear, Bingham, Herschel-Bulkley and Casson laws (physics-spec §2.2,
# §2.12), each with one yield stress per field level (HB: also K and n per
# level), fitted to the same 250 points and ranked by AIC and BIC (loss: none,
# Gaussian errors) and R^2. Outputs: fit_compare.csv, fit_compare_data.csv and
# its figure, fit_summary.json (section `compare`).
# Data: data/saberi2021_flow_curves.csv (see its "# source:" line).
fit: 1
data:
  file: data/saberi2021_flow_curves.csv
  columns: {field: H_kA_per_m_inferred, shear_rate: shear_rate_1_per_s, shear_stress: shear_stress_Pa}
  units: {field: kA/m, shear_rate: 1/s, shear_stress: Pa}
  where: {sample_id: sam.31}
model: {compare: [bilinear, bingham, herschel_bulkley, casson]}
