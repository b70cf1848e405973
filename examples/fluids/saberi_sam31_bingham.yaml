# Regenerate: rotordyn fit examples/fit/saberi_sam31_joint_bingham.yaml -o out/fit/sam31_joint_bingham && cp out/fit/sam31_joint_bingham/saberi_sam31_bingham.yaml examples/fluids/saberi_sam31_bingham.yaml (then put this line back on top)
# MR fluid file (netlist-schema §6), written by rotordyn
fluid: 1
name: "Saberi 2021 sam.31 (2 vol% magnetite, 100 cP silicone oil), Bingham"
source: "rotordyn fit of examples/fit/data/saberi2021_flow_curves.csv; source: github hsisaberi/magnetite-based-magnetorheological, file dataset.xlsx (Sheet1), commit c99d1bfdf9b0722dfe2aa1c8749f370276e428dd (HEAD 04d6541ba63c4cfbedfcb0505758622040018de9); data of Saberi, Esmaeilnezhad & Choi, J. Ind. Eng. Chem. 2021, doi:10.1016/j.jiec.2021.04.047. Raw rheometer flow curves, lab-made magnetite/silicone-oil MRF (not commercial). field_setting_raw is the sheet column \"Magnetic Field Strength\" as stored (unit not stated in the sheet); H_kA_per_m_inferred maps 0/200/400/600/800 to the 0/34/68/102/137 kA/m listed in the repo README (inferred by order, ~0.171 kA/m per unit). This file holds samples sam.31, sam.34, sam.36, sam.38 and sam.40 of the ten in the source."
constitutive:
  law: bingham
  viscosity: 0.22616421480158852
yield_stress:
  law: saturating
  field_unit: kA/m
  stress_unit: kPa
  tau_sat: 0.010004943002978739
  h_sat: 65.109838187778763
fitted_shear_rate: [0.01, 100]  # 1/s, the flow curves fitted
