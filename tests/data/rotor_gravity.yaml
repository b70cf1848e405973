netlist: 1
title: Unbalance-free rotor on two ball bearings under gravity (varying-compliance test)
# Paper Sec. 3.2 bearing data (physics-spec §4) on a 4-element shaft; outer rings m_o = 0.23 kg on
# squirrel cages k_a = 1e7 N/m, journal dampers c_e = 400 N s/m (physics-spec §5), no MRD.
# Gravity loads both bearings past their 30 um clearance, so the loaded zone turns with the cage
# and the journal moves at the varying-compliance frequency N_b r_i/(r_i + r_o) omega.
parameters:
  speed: 500 rad/s
environment: {gravity: [0, -9.81 m/s^2]}
blocks:
  - name: shaft
    type: shaft.timoshenko
    params: {length: 0.6 m, diameter: 50 mm, segments: 4, E: 210 GPa, poisson: 0.3,
             rho: 7850 kg/m^3, shear_coefficient: 0.9}
  - {name: disc, type: disc.rigid, params: {diameter: 0.4 m, width: 30 mm, rho: 7850 kg/m^3}}
  - name: brg_l
    type: bearing.ball
    params: {balls: 8, r_inner: 59.2 mm, r_outer: 70.9 mm, contact_stiffness: 1.33e10 N/m^1.5,
             clearance: 30 um}
  - {name: brg_r, type: bearing.ball, params: {like: brg_l}}
  - {name: ring_l, type: mass.point2, params: {mass: 0.23 kg}}
  - {name: ring_r, type: mass.point2, params: {like: ring_l}}
  - {name: cage_l, type: spring.squirrel_cage, params: {stiffness: 1e7 N/m}}
  - {name: cage_r, type: spring.squirrel_cage, params: {like: cage_l}}
  - {name: ce_l, type: damper.linear, params: {cxx: 400 N*s/m, cyy: 400 N*s/m}}
  - {name: ce_r, type: damper.linear, params: {like: ce_l}}
connections:
  - [shaft.n2, disc.at]
  - [shaft.n0, brg_l.inner, ce_l.a]
  - [shaft.n4, brg_r.inner, ce_r.a]
  - [brg_l.outer, ring_l.p, cage_l.a]
  - [brg_r.outer, ring_r.p, cage_r.a]
  - [ground, cage_l.b, cage_r.b, ce_l.b, ce_r.b]
solver: {max_order: 2}
analyses:
  - {name: spec, type: spectrum, speed: $speed, settle: 10 rev, record: 32 rev, initial: rest,
     node: [brg_l.inner.x, brg_l.inner.y], samples_per_rev: 64, file: spectrum.csv}
