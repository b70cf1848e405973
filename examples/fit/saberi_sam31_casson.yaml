# Flow curves of the lab magnetite/silicone-oil MRF sam.31 (Saberi et al.
# 2021): shear stress vs shear rate at five field levels (0-137 kA/m), the
# casson law (physics-spec §2.2) with one yield stress per level.
# Data: data/saberi2021_flow_curves.csv (see its "# source:" line).
fit: 1
data:
  file: data/saberi2021_flow_curves.csv
  columns: {field: H_kA_per_m_inferred, shear_rate: shear_rate_1_per_s, shear_stress: shear_stress_Pa}
  units: {field: kA/m, shear_rate: 1/s, shear_stress: Pa}
  where: {sample_id: sam.31}
model: {constitutive: casson}
