netlist: 1
title: Wang et al. 2019 rotor with no solver keys (defaults test)
# examples/paper/rotor_mrd.yaml (blocks and connections as there) with its `solver:` block and its
# analyses deleted, as a user writes it (issue 12 item 1; /work/shared/trials/new-user/). The
# tests and bench/bench_solver_auto.c run it beside the example's tuned settings.
parameters:
  I: 0.3 A
  rho: 7850 kg/m^3
blocks:
  - name: shaft
    type: shaft.timoshenko
    params: {length: 0.6 m, diameter: 50 mm, segments: 10, E: 210 GPa, poisson: 0.4, rho: $rho,
             shear_coefficient: 0.9}
  - {name: disc, type: disc.rigid, params: {diameter: 0.4 m, width: 30 mm, rho: $rho}}
  - {name: unb, type: unbalance, params: {mass: 29.594 kg, eccentricity: 0.15 mm}}
  - name: brg_l
    type: bearing.ball
    params: {balls: 8, r_inner: 59.2 mm, r_outer: 70.9 mm, contact_stiffness: 1.33e10 N/m^1.5,
             clearance: 30 um, contact_angle: 0 deg}
  - {name: brg_r, type: bearing.ball, params: {like: brg_l}}
  - {name: ce_l, type: damper.linear, params: {cxx: 400 N*s/m, cyy: 400 N*s/m}}
  - {name: ce_r, type: damper.linear, params: {like: ce_l}}
  - {name: ring_l, type: mass.point2, params: {mass: 0.23 kg}}
  - {name: ring_r, type: mass.point2, params: {like: ring_l}}
  - {name: cage_l, type: spring.squirrel_cage, params: {stiffness: 1e7 N/m}}
  - {name: cage_r, type: spring.squirrel_cage, params: {like: cage_l}}
  - name: mrd_l
    type: mrd.squeeze_film
    params: {length: 50 mm, radius: 75 mm, clearance: 1 mm, coil_turns: 100, current: $I,
             fluid: {file: ../../examples/fluids/sg_mrf2035.yaml}}
  - {name: mrd_r, type: mrd.squeeze_film, params: {like: mrd_l}}
connections:
  - [shaft.n5, disc.at, unb.at]
  - [shaft.n0, brg_l.inner, ce_l.a]
  - [shaft.n10, brg_r.inner, ce_r.a]
  - [brg_l.outer, ring_l.p, cage_l.a, mrd_l.journal]
  - [brg_r.outer, ring_r.p, cage_r.a, mrd_r.journal]
  - [ground, ce_l.b, ce_r.b, cage_l.b, cage_r.b, mrd_l.housing, mrd_r.housing]
