netlist: 1
title: Wang et al. 2019 rotor - which unstated assumptions move omega_c and A_Pc toward Fig. 12
# The rotor of rotor_mrd.yaml (the paper as printed; docs/paper-reproduction.md) with the inputs the
# paper leaves open made top-level parameters, and a Latin-hypercube `study` over them within
# plausible ranges (docs/studies.md, "Showcase"). Results: omega_c and A_Pc at 0, 0.3 and 0.5 A
# (peak_speed@I=..., peak_amplitude@I=...). The defaults below are the printed model (m_b ~ 0,
# solid disc, nu 0.4, bearings at the ends of the 0.6 m shaft, 30 um clearance): `--analysis
# baseline` runs it at the study's resolution. Not varied: the yield-law sign variant and the MRD's
# field model (fluid and block options, not parameters; docs/studies.md says why).
#   rotordyn run examples/paper/assumptions_study.yaml -o out/assumptions      (about 5 min, 2 cores)
#   mpirun -n 4 rotordyn run examples/paper/assumptions_study.yaml -o out/assumptions
parameters:
  I: 0.3 A
  rho: 7850 kg/m^3
  m_b: 0.001 kg       # journal (inner ring) mass at each bearing: not given (0 in rotor_mrd.yaml)
  bore: 0 m           # disc bore: 0 solid (29.594 kg), 50 mm bored for the shaft (29.13 kg)
  nu: 0.4             # Poisson's ratio: 0.4 as printed, 0.3 likely for steel
  span: 0.6 m         # bearing span = shaft length (bearings at the shaft ends)
  clr: 30 um          # ball-bearing radial clearance (printed 30 um)
  # coarse sweep resolution of the study (rotor_mrd.yaml: 50 -> 5 rad/s, 60 + 20 rev)
  sweep_step: 50 rad/s
  refine: 25 rad/s
  settle: 20 rev
  record: 8 rev
  rtol: 1e-4
  samples: 12         # points of the study
blocks:
  - name: shaft
    type: shaft.timoshenko
    params: {length: $span, diameter: 50 mm, segments: 10, E: 210 GPa, poisson: $nu, rho: $rho,
             shear_coefficient: 0.9}
  - {name: disc, type: disc.rigid, params: {diameter: 0.4 m, width: 30 mm, rho: $rho,
                                            inner_diameter: $bore}}
  - {name: unb, type: unbalance, params: {mass: 29.594 kg, eccentricity: 0.15 mm}}
  - {name: jm_l, type: mass.point2, params: {mass: $m_b}}
  - {name: jm_r, type: mass.point2, params: {like: jm_l}}
  - name: brg_l
    type: bearing.ball
    params: {balls: 8, r_inner: 59.2 mm, r_outer: 70.9 mm, contact_stiffness: 1.33e10 N/m^1.5,
             clearance: $clr, contact_angle: 0 deg}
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
  - [shaft.n0, brg_l.inner, ce_l.a, jm_l.p]
  - [shaft.n10, brg_r.inner, ce_r.a, jm_r.p]
  - [brg_l.outer, ring_l.p, cage_l.a, mrd_l.journal]
  - [brg_r.outer, ring_r.p, cage_r.a, mrd_r.journal]
  - [ground, ce_l.b, ce_r.b, cage_l.b, cage_r.b, mrd_l.housing, mrd_r.housing]
solver:
  rtol: $rtol
  atol: {displacement: 1e-9 m, rotation: 1e-8 rad, velocity: 1e-6 m/s, angular_velocity: 1e-5 rad/s}
  max_order: 2
analyses:
  # The printed model at the study's resolution (the reference the study's points compare with).
  - name: baseline
    type: parameter_sweep
    parameter: I
    values: [0 A, 0.3 A, 0.5 A]
    jobs: 2
    point_results: [peak_speed, peak_amplitude]
    file: baseline.csv
    analysis: {name: wc, type: sweep, speed: {from: 400 rad/s, to: 750 rad/s, step: $sweep_step},
               refine_step: $refine, settle: $settle, record: $record, node: [disc.x, disc.y],
               file: sweep.csv}
  # The unstated inputs as a Latin hypercube of 12 points (seed 1), each point the three currents.
  - name: assumptions
    type: study
    parameters:
      m_b: {distribution: uniform, low: 0.001 kg, high: 1 kg}
      bore: [0 m, 50 mm]
      nu: [0.3, 0.4]
      span: {distribution: uniform, low: 0.5 m, high: 0.6 m}
      clr: {distribution: uniform, low: 10 um, high: 50 um}
    design: lhs
    samples: $samples
    seed: 1
    jobs: 2
    file: assumptions.csv
    analysis:
      name: currents
      type: parameter_sweep
      parameter: I
      values: [0 A, 0.3 A, 0.5 A]
      jobs: 1
      point_results: [peak_speed, peak_amplitude]
      plots: none
      analysis: {name: wc, type: sweep, speed: {from: 400 rad/s, to: 750 rad/s, step: $sweep_step},
                 refine_step: $refine, settle: $settle, record: $record, node: [disc.x, disc.y],
                 plots: none, file: sweep.csv}
