# SG-MRF2035 as used by Wang et al., Appl. Sci. 2019, 9, 2247 (Eq. 11), with the
# "variant R" signs and units of physics-spec §2.9 (H in kA/m, tau_y in kPa).
fluid: 1
name: SG-MRF2035
source: "Wang, Zhang, Ma, Yu, Appl. Sci. 2019, 9(11), 2247, Eq. 11; signs and units per docs/mrd-model.md"
constitutive: {law: bilinear, viscosity: 0.3 Pa*s, core_viscosity_ratio: 500}
yield_stress:
  law: rational
  field_unit: kA/m
  stress_unit: kPa
  a1: 0.0297
  a2: 19.75
  a3: 11020.0
  a4: -24820.0
  c1: -22.29
  c2: 26010.0
  clip: true
