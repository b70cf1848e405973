# Joint fit of the sam.31 flow curves (Saberi et al. 2021): the bi-viscous
# Casson law (physics-spec §2.12), sqrt(tau) = sqrt(tau_y(H)) + sqrt(eta_C
# gdot), with tau_y(H) from the saturating law (§2.9) and one Casson
# viscosity eta_C, so one fit gives a fluid file for mrd.squeeze_film.
# Data: data/saberi2021_flow_curves.csv (see its "# source:" line).
fit: 1
name: Saberi 2021 sam.31 (2 vol% magnetite, 100 cP silicone oil), Casson
data:
  file: data/saberi2021_flow_curves.csv
  columns: {field: H_kA_per_m_inferred, shear_rate: shear_rate_1_per_s, shear_stress: shear_stress_Pa}
  units: {field: kA/m, shear_rate: 1/s, shear_stress: Pa}
  where: {sample_id: sam.31}
model: {yield_stress: saturating, constitutive: casson}
file: saberi_sam31_casson.yaml
