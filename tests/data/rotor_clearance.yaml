netlist: 1
title: Rotor floating inside its ball-bearing clearance (zero bearing force test)
# The rotor of rotor_gravity.yaml without gravity and with a tiny unbalance m e = 29.594 kg x 0.1 um:
# the journals orbit (and drift, from rest) by a few micrometres, well inside the 30 um clearance,
# so every ball stays unloaded and the bearing force must be exactly zero (physics-spec §4, H(delta)).
blocks:
  - name: shaft
    type: shaft.timoshenko
    params: {length: 0.6 m, diameter: 50 mm, segments: 4, E: 210 GPa, poisson: 0.3,
             rho: 7850 kg/m^3, shear_coefficient: 0.9}
  - {name: disc, type: disc.rigid, params: {diameter: 0.4 m, width: 30 mm, rho: 7850 kg/m^3}}
  - {name: unb, type: unbalance, params: {mass: 29.594 kg, eccentricity: 0.1 um}}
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
solver: {max_order: 2}
connections:
  - [shaft.n2, disc.at, unb.at]
  - [shaft.n0, brg_l.inner, ce_l.a]
  - [shaft.n4, brg_r.inner, ce_r.a]
  - [brg_l.outer, ring_l.p, cage_l.a]
  - [brg_r.outer, ring_r.p, cage_r.a]
  - [ground, cage_l.b, cage_r.b, ce_l.b, ce_r.b]
