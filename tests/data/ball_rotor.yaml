netlist: 1
title: Rotor on two ball bearings with outer-ring masses and squirrel cages (Jacobian test)
# Bearing data: physics-spec §4 (Sec. 3.2 of the seed paper); m_o = 0.23 kg, k_a = 1e7 N/m
# (physics-spec §5), journal damping c_e = 400 N s/m.
blocks:
  - name: shaft
    type: shaft.timoshenko
    params: {length: 0.6 m, diameter: 50 mm, segments: 4, E: 210 GPa, poisson: 0.3,
             rho: 7850 kg/m^3}
  - {name: disc, type: disc.rigid, params: {diameter: 0.4 m, width: 30 mm, rho: 7850 kg/m^3}}
  - {name: unb, type: unbalance, params: {mass: 29.594 kg, eccentricity: 0.15 mm}}
  - name: brg_l
    type: bearing.ball
    params: {balls: 8, r_inner: 59.2 mm, r_outer: 70.9 mm, contact_stiffness: 1.33e10 N/m^1.5,
             clearance: 30 um, damping: 0}
  - {name: brg_r, type: bearing.ball, params: {like: brg_l}}
  - {name: ring_l, type: mass.point2, params: {mass: 0.23 kg}}
  - {name: ring_r, type: mass.point2, params: {mass: 0.23 kg}}
  - {name: cage_l, type: spring.squirrel_cage, params: {stiffness: 1e7 N/m}}
  - {name: cage_r, type: spring.squirrel_cage, params: {stiffness: 1e7 N/m}}
  - {name: ce_l, type: damper.linear, params: {cxx: 400 N*s/m, cyy: 400 N*s/m}}
  - {name: ce_r, type: damper.linear, params: {like: ce_l}}
connections:
  - [shaft.n2, disc.at, unb.at]
  - [shaft.n0, brg_l.inner, ce_l.a]
  - [shaft.n4, brg_r.inner, ce_r.a]
  - [brg_l.outer, ring_l.p, cage_l.a]
  - [brg_r.outer, ring_r.p, cage_r.a]
  - [ground, cage_l.b, cage_r.b, ce_l.b, ce_r.b]
