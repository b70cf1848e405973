netlist: 1
title: The seed paper's MRD with the sam.31 fluid fitted by each constitutive law
# Four copies of the paper's damper (L = 50 mm, R = 75 mm, c = 1 mm, 100 turns), each with its
# ring and squirrel cage, filled with the Saberi 2021 sam.31 fluid as fitted jointly (saturating
# tau_y(H)) by the bilinear, Bingham, Herschel-Bulkley and Casson laws. The fluid files in
# examples/fluids/saberi_sam31_{bilinear,bingham,hb,casson}.yaml were written by
#   rotordyn fit examples/fit/saberi_sam31_joint{,_bingham,_hb,_casson}.yaml
# and are used unchanged. Each `mrd` analysis characterises one damper on circular centred
# orbits (physics-spec §2.10): `paper_LAW` at the paper's orbit (eps = 0.6, 350 rad/s), where the
# wall shear rates (~1e4..1e5 1/s) lie far above the fitted data (0.01..100 1/s), and `slow_LAW`
# at eps = 0.1, 1 rad/s (wall shear rates ~1..20 1/s), inside them. docs/fitting.md compares them.
# Run: rotordyn run examples/fit/mrd_sam31_laws.yaml -o out/mrd_sam31_laws
blocks:
  - name: mrd_bilinear
    type: mrd.squeeze_film
    params: {length: 50 mm, radius: 75 mm, clearance: 1 mm, coil_turns: 100, current: 0.5 A,
             fluid: {file: ../fluids/saberi_sam31_bilinear.yaml}}
  - {name: ring_bilinear, type: mass.point2, params: {mass: 0.23 kg}}
  - {name: cage_bilinear, type: spring.squirrel_cage, params: {stiffness: 1e7 N/m}}
  - name: mrd_bingham
    type: mrd.squeeze_film
    params: {length: 50 mm, radius: 75 mm, clearance: 1 mm, coil_turns: 100, current: 0.5 A,
             fluid: {file: ../fluids/saberi_sam31_bingham.yaml}}
  - {name: ring_bingham, type: mass.point2, params: {mass: 0.23 kg}}
  - {name: cage_bingham, type: spring.squirrel_cage, params: {stiffness: 1e7 N/m}}
  - name: mrd_hb
    type: mrd.squeeze_film
    params: {length: 50 mm, radius: 75 mm, clearance: 1 mm, coil_turns: 100, current: 0.5 A,
             fluid: {file: ../fluids/saberi_sam31_hb.yaml}}
  - {name: ring_hb, type: mass.point2, params: {mass: 0.23 kg}}
  - {name: cage_hb, type: spring.squirrel_cage, params: {stiffness: 1e7 N/m}}
  - name: mrd_casson
    type: mrd.squeeze_film
    params: {length: 50 mm, radius: 75 mm, clearance: 1 mm, coil_turns: 100, current: 0.5 A,
             fluid: {file: ../fluids/saberi_sam31_casson.yaml}}
  - {name: ring_casson, type: mass.point2, params: {mass: 0.23 kg}}
  - {name: cage_casson, type: spring.squirrel_cage, params: {stiffness: 1e7 N/m}}
connections:
  - [mrd_bilinear.journal, ring_bilinear.p, cage_bilinear.a]
  - [ground, mrd_bilinear.housing, cage_bilinear.b]
  - [mrd_bingham.journal, ring_bingham.p, cage_bingham.a]
  - [ground, mrd_bingham.housing, cage_bingham.b]
  - [mrd_hb.journal, ring_hb.p, cage_hb.a]
  - [ground, mrd_hb.housing, cage_hb.b]
  - [mrd_casson.journal, ring_casson.p, cage_casson.a]
  - [ground, mrd_casson.housing, cage_casson.b]
analyses:
  - name: paper_bilinear
    type: mrd
    block: mrd_bilinear
    orbit: {eccentricity_ratio: 0.6, whirl: 350 rad/s}
    current: [0 A, 0.5 A, 1 A, 1.5 A, 2 A]
    distributions: false
    file: paper_bilinear.csv
  - name: paper_bingham
    type: mrd
    block: mrd_bingham
    orbit: {eccentricity_ratio: 0.6, whirl: 350 rad/s}
    current: [0 A, 0.5 A, 1 A, 1.5 A, 2 A]
    distributions: false
    file: paper_bingham.csv
  - name: paper_hb
    type: mrd
    block: mrd_hb
    orbit: {eccentricity_ratio: 0.6, whirl: 350 rad/s}
    current: [0 A, 0.5 A, 1 A, 1.5 A, 2 A]
    distributions: false
    file: paper_hb.csv
  - name: paper_casson
    type: mrd
    block: mrd_casson
    orbit: {eccentricity_ratio: 0.6, whirl: 350 rad/s}
    current: [0 A, 0.5 A, 1 A, 1.5 A, 2 A]
    distributions: false
    file: paper_casson.csv
  - name: slow_bilinear
    type: mrd
    block: mrd_bilinear
    orbit: {eccentricity_ratio: 0.1, whirl: 1 rad/s}
    current: [0 A, 0.5 A, 1 A, 1.5 A, 2 A]
    distributions: false
    file: slow_bilinear.csv
  - name: slow_bingham
    type: mrd
    block: mrd_bingham
    orbit: {eccentricity_ratio: 0.1, whirl: 1 rad/s}
    current: [0 A, 0.5 A, 1 A, 1.5 A, 2 A]
    distributions: false
    file: slow_bingham.csv
  - name: slow_hb
    type: mrd
    block: mrd_hb
    orbit: {eccentricity_ratio: 0.1, whirl: 1 rad/s}
    current: [0 A, 0.5 A, 1 A, 1.5 A, 2 A]
    distributions: false
    file: slow_hb.csv
  - name: slow_casson
    type: mrd
    block: mrd_casson
    orbit: {eccentricity_ratio: 0.1, whirl: 1 rad/s}
    current: [0 A, 0.5 A, 1 A, 1.5 A, 2 A]
    distributions: false
    file: slow_casson.csv
