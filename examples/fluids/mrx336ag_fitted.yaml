# Regenerate: rotordyn fit examples/fit/mrx336ag_saturating.yaml -o out/fit/sat && cp out/fit/sat/mrx336ag_saturating.yaml examples/fluids/mrx336ag_fitted.yaml
# MR fluid file (netlist-schema §6), written by rotordyn
fluid: 1
name: "LORD MRX-336AG (saturating law, fitted)"
source: "rotordyn fit of examples/fit/data/mrx336ag_tau_y_vs_B.csv; source: github nacanega/MAE-ECE-535-Semi-Active-Haptic-Device, file handoutData.mat, commit 6fe4abd2221cfafe1d8002db00feff87942253d2 (unchanged at HEAD 33fe7993159960c9d6d46839ba8ddc9a70735c03); NC State MAE/ECE 535 course handout data for LORD MRX-336AG (silicone-based MR fluid), evidently digitised from the LORD product-bulletin curves. Values are the stored MATLAB doubles, printed with repr(). Variable Btau: col1 B in T, col2 tau_y in kPa (MRforce.m multiplies col2 by 1000 to get Pa)."
constitutive:
  law: bilinear
  viscosity: 0.29999999999999999
  core_viscosity_ratio: 500
yield_stress:
  law: saturating
  field_unit: kA/m
  stress_unit: kPa
  tau_sat: 66.075481540887068
  h_sat: 164.76313954508882
