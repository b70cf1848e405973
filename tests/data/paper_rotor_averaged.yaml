netlist: 1
title: Wang et al. 2019 rotor, averaged ball-bearing cage - continuation against time marching
# The acceptance test of issue 13 (tests/test_paper_continuation.c, docs/periodic.md §8): the blocks,
# connections and solver settings of examples/paper/rotor_mrd.yaml with `cage: averaged` on both
# ball bearings, and two analyses of the SAME model over the resonance band at 0, 0.3 and 0.5 A:
# a continuation of periodic orbits (peak refined by golden section) and a time-marching sweep
# (refined at 5 rad/s, at_peak run), plus a `periodic` analysis started from a 5-revolution
# transient whose Newton residual history the test prints.
#   rotordyn run tests/data/paper_rotor_averaged.yaml -o out/accept --no-plots
parameters:
  I: 0.3 A              # MRD coil current of both dampers
  rho: 7850 kg/m^3
  speed: 520 rad/s
  rtol: 1e-4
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
             clearance: 30 um, contact_angle: 0 deg, cage: averaged}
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
solver:
  rtol: $rtol
  atol: {displacement: 1e-9 m, rotation: 1e-8 rad, velocity: 1e-6 m/s, angular_velocity: 1e-5 rad/s}
  max_order: 2
analyses:
  - name: co
    type: parameter_sweep
    parameter: I
    values: [0 A, 0.3 A, 0.5 A]
    file: continuation.csv
    analysis: {name: co, type: continuation, from: 440 rad/s, to: 620 rad/s,
               locate_tol: 0.05 rad/s, node: [disc.x, disc.y]}
  - name: sw
    type: parameter_sweep
    parameter: I
    values: [0 A, 0.3 A, 0.5 A]
    file: sweep.csv
    analysis: {name: sw, type: sweep, speed: {from: 440 rad/s, to: 620 rad/s, step: 45 rad/s},
               refine_step: 5 rad/s, settle: 40 rev, record: 10 rev, node: [disc.x, disc.y],
               at_peak: true, file: sweep.csv}
  - {name: newton, type: periodic, speed: $speed, settle: 5 rev, node: [disc.x, disc.y]}
