netlist: 1
title: Wang et al. 2019 rotor - rotating against averaged ball-bearing cage in the time domain
# The rotor of rotor_mrd.yaml (blocks, connections and solver settings as there) with the Fig. 12
# speed sweep run twice at 0, 0.3 and 0.5 A: once with the balls on the rotating cage (the default,
# `cage: rotating`: the ball passes at N_b r_i/(r_i + r_o) omega = 3.64 omega make the forcing
# quasi-periodic) and once with the contact forces averaged over the cage angle (`cage: averaged`,
# the model the periodic and continuation analyses need; parameter_sweep `set:`). Then a long
# Poincare section at 0.5 A near omega_c with the rotating cage: tools/cage_phase.py tells a
# modulated period-1 orbit (the section a smooth function of the ball-pass phase) from a torus.
# docs/paper-reproduction.md ("Rotating against averaged cage") has the numbers and the commands.
#   rotordyn run examples/paper/cage_compare.yaml -o out/cage --no-plots      (about 6 min, 1 core)
parameters:
  I: 0.3 A
  rho: 7850 kg/m^3
  sweep_step: 50 rad/s  # coarse speed grid (rotor_mrd.yaml's) ...
  refine: 5 rad/s       # ... refined around the peak
  settle: 60 rev
  record: 20 rev
  rtol: 1e-4
  p_speed: 558 rad/s    # the Poincare section's speed (omega_c at 0.5 A, rotating cage: 557.9)
  p_settle: 200 rev
  p_record: 400 rev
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
             clearance: 30 um, contact_angle: 0 deg, cage: rotating}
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
             fluid: {file: ../fluids/sg_mrf2035.yaml}}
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
  max_steps: 10000000    # the 600-revolution Poincare run (~1600 steps per revolution)
analyses:
  - name: rotating
    type: parameter_sweep
    parameter: I
    values: [0 A, 0.3 A, 0.5 A]
    jobs: 1
    file: rotating.csv
    analysis: {name: wc_rot, type: sweep, speed: {from: 400 rad/s, to: 700 rad/s, step: $sweep_step},
               refine_step: $refine, settle: $settle, record: $record, node: [disc.x, disc.y],
               file: sweep_rot.csv}
  - name: averaged
    type: parameter_sweep
    parameter: I
    values: [0 A, 0.3 A, 0.5 A]
    jobs: 1
    set: {brg_l.cage: averaged, brg_r.cage: averaged}
    file: averaged.csv
    analysis: {name: wc_avg, type: sweep, speed: {from: 400 rad/s, to: 700 rad/s, step: $sweep_step},
               refine_step: $refine, settle: $settle, record: $record, node: [disc.x, disc.y],
               file: sweep_avg.csv}
  - name: section
    type: parameter_sweep
    parameter: I
    values: [0.5 A]
    jobs: 1
    file: section.csv
    analysis: {name: sec, type: poincare, speed: $p_speed, settle: $p_settle, record: $p_record,
               node: [disc.x, disc.y], file: poincare.csv}
