netlist: 1
title: The paper's rotor system on a 4-element shaft with each MRD replaced by a linear spring and damper
# examples/paper/rotor_mrd.yaml (seed paper Sec. 3.2, physics-spec §4-§5) with 4 instead of 10 shaft
# elements, to keep the Debug test fast: disc, unbalance m_d e, ball bearings, outer rings on
# squirrel cages in parallel with linear equivalents of the MRDs, journal
# dampers; rotor_mrd_small.yaml with the MRDs swapped for damper.linear + spring.linear.
# K_l, C_l (K_r, C_r): the MRD's K_eq and C_eq at the orbit of the nonlinear run
# (tests/test_rotor_system.c sets them with overrides).
parameters:
  ecc: 0.15 mm
  speed: 500 rad/s
  K_l: 0 N/m
  C_l: 4400 N*s/m
  K_r: 0 N/m
  C_r: 4400 N*s/m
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
  - {name: mrd_l, type: damper.linear, params: {cxx: $C_l, cyy: $C_l}}
  - {name: mrd_r, type: damper.linear, params: {cxx: $C_r, cyy: $C_r}}
  - {name: keq_l, type: spring.linear, params: {kxx: $K_l, kyy: $K_l}}
  - {name: keq_r, type: spring.linear, params: {kxx: $K_r, kyy: $K_r}}
connections:
  - [shaft.n2, disc.at, unb.at]
  - [shaft.n0, brg_l.inner, ce_l.a]
  - [shaft.n4, brg_r.inner, ce_r.a]
  - [brg_l.outer, ring_l.p, cage_l.a, mrd_l.a, keq_l.a]
  - [brg_r.outer, ring_r.p, cage_r.a, mrd_r.a, keq_r.a]
  - [ground, ce_l.b, ce_r.b, cage_l.b, cage_r.b, mrd_l.b, mrd_r.b, keq_l.b, keq_r.b]
solver: {rtol: 1e-6, max_order: 2}
