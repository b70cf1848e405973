netlist: 1
title: The paper's rotor system on a 4-element shaft (MRD tests)
# examples/paper/rotor_mrd.yaml (seed paper Sec. 3.2, physics-spec §4-§5) with 4 instead of 10 shaft
# elements, to keep the Debug test fast: disc, unbalance m_d e, ball bearings, outer rings on
# squirrel cages in parallel with MRDs (Sec. 3.1 geometry, default SG-MRF2035 fluid), journal
# dampers. The unbalance eccentricity is a parameter so a test can choose the orbit size.
parameters:
  I: 0 A
  ecc: 0.15 mm
  speed: 500 rad/s
blocks:
  - name: shaft
    type: shaft.timoshenko
    params: {length: 0.6 m, diameter: 50 mm, segments: 4, E: 210 GPa, poisson: 0.4,
             rho: 7850 kg/m^3, shear_coefficient: 0.9}
  - {name: disc, type: disc.rigid, params: {diameter: 0.4 m, width: 30 mm, rho: 7850 kg/m^3}}
  - {name: unb, type: unbalance, params: {mass: 29.594 kg, eccentricity: $ecc}}
  - name: brg_l
    type: bearing.ball
    params: {balls: 8, r_inner: 59.2 mm, r_outer: 70.9 mm, contact_stiffness: 1.33e10 N/m^1.5,
             clearance: 30 um}
  - {name: brg_r, type: bearing.ball, params: {like: brg_l}}
  - {name: ce_l, type: damper.linear, params: {cxx: 400 N*s/m, cyy: 400 N*s/m}}
  - {name: ce_r, type: damper.linear, params: {like: ce_l}}
  - {name: ring_l, type: mass.point2, params: {mass: 0.23 kg}}
  - {name: ring_r, type: mass.point2, params: {like: ring_l}}
  - {name: cage_l, type: spring.squirrel_cage, params: {stiffness: 1e7 N/m}}
  - {name: cage_r, type: spring.squirrel_cage, params: {like: cage_l}}
  - name: mrd_l
    type: mrd.squeeze_film
    params: {length: 50 mm, radius: 75 mm, clearance: 1 mm, coil_turns: 100, current: $I}
  - {name: mrd_r, type: mrd.squeeze_film, params: {like: mrd_l}}
connections:
  - [shaft.n2, disc.at, unb.at]
  - [shaft.n0, brg_l.inner, ce_l.a]
  - [shaft.n4, brg_r.inner, ce_r.a]
  - [brg_l.outer, ring_l.p, cage_l.a, mrd_l.journal]
  - [brg_r.outer, ring_r.p, cage_r.a, mrd_r.journal]
  - [ground, ce_l.b, ce_r.b, cage_l.b, cage_r.b, mrd_l.housing, mrd_r.housing]
solver: {rtol: 1e-6, max_order: 2}
analyses:
  # Poincaré sampling check: the section and a finely sampled transient of the same run
  # (settle_max = settle: the check is of the sampling, the 4 rev are not a steady state).
  - {name: sec, type: poincare, speed: $speed, settle: 4 rev, settle_max: 4 rev, record: 16 rev,
     node: [disc.x, disc.y], file: poincare.csv}
  - {name: tr, type: transient, speed: $speed, t_stop: 20.5 rev, dt_out: 0.05 ms,
     outputs: [disc.x, disc.y, disc.vx, disc.vy], file: transient.csv}
