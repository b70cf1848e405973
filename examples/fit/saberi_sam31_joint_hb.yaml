# Joint fit of the sam.31 flow curves (Saberi et al. 2021): the bi-viscous
# Herschel-Bulkley law (physics-spec §2.12) with tau_y(H) from the saturating
# law (§2.9) the consistency K(H) a saturating law
# of the field and one flow index n, so one fit gives a fluid file for mrd.squeeze_film.
# Data: data/saberi2021_flow_curves.csv (see its "# source:" line).
fit: 1
name: Saberi 2021 sam.31 (2 vol% magnetite, 100 cP silicone oil), Herschel-Bulkley
data:
  file: data/saberi2021_flow_curves.csv
  columns: {field: H_kA_per_m_inferred, shear_rate: shear_rate_1_per_s, shear_stress: shear_stress_Pa}
  units: {field: kA/m, shear_rate: 1/s, shear_stress: Pa}
  where: {sample_id: sam.31}
model: {yield_stress: saturating, constitutive: herschel_bulkley, consistency: saturating,
        flow_index: constant, shear_rate_ref: 1 1/s}
file: saberi_sam31_hb.yaml
