netlist: 1
title: Wang et al. 2019 rotor - ball bearings, squirrel cages and MR squeeze-film dampers
# The seed paper's Sec. 2.2-2.3 and 3.2 system (physics-spec §4-§6), as printed:
#   shaft D_s = 0.05 m, L_s = 0.6 m, 10 Timoshenko elements, E = 210 GPa, nu = 0.4, kappa = 0.9,
#   rho = 7850 kg/m^3; solid disc D_d = 0.4 m, B_d = 0.03 m at mid-span (29.594 kg);
#   unbalance m_d e with e = 0.15 mm;
#   ball bearings at both shaft ends: r_i = 59.2 mm, r_o = 70.9 mm, C_b = 1.33e10 N/m^1.5,
#   radial clearance 30 um, 8 balls, contact angle 0; journal damping c_e = 400 N s/m;
#   bearing outer ring m_o = 0.23 kg on a squirrel cage k_a = 1e7 N/m in parallel with an MRD
#   (Sec. 3.1: L = 50 mm, R = 75 mm, c = 1 mm, N = 100, eta = 0.3 Pa s, alpha = 500, SG-MRF2035).
# Assumptions the paper leaves open (docs/paper-reproduction.md): m_b = 0, bearings at the shaft
# ends, solid disc, no gravity, no shaft material damping, both supports identical, start from rest.
parameters:
  I: 0.3 A              # MRD coil current of both dampers
  rho: 7850 kg/m^3
  speed: 500 rad/s
  # Resolution of the paper reproduction (make run); `make run FULL=1` sets the fine values
  # (README, "Paper reproduction"): sweep_step 5 rad/s, settle 150 rev, record 50 rev, I_step 0.05 A.
  sweep_step: 50 rad/s  # coarse speed grid of the omega_c sweeps ...
  refine: 5 rad/s       # ... refined around the peak with this step
  settle: 60 rev        # revolutions discarded at each speed (continuation from the previous speed)
  record: 20 rev        # revolutions recorded at each speed
  I_step: 0.1 A         # current grid of Fig. 12
  rtol: 1e-4            # amplitudes within 0.01 % of rtol 1e-6 (bench/bench_rotor_mrd)
  c_from: 460 rad/s     # resonance band of the continuation Fig. 12 (omega_c is 491-569 rad/s
  c_to: 600 rad/s       # over 0-0.6 A: docs/periodic.md §8)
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
analyses:
  # --- The MRD alone (paper Sec. 3.1, Figs. 5-11): circular centred orbits, no time integration.
  - {name: mrd_current, type: mrd, block: mrd_l, orbit: {eccentricity_ratio: 0.6, whirl: 350 rad/s},
     current: {from: 0 A, to: 3 A, step: 0.05 A}, distributions: false, file: mrd/current_sweep.csv}
  - {name: mrd_core, type: mrd, block: mrd_l, orbit: {eccentricity_ratio: 0.6, whirl: 350 rad/s},
     current: {from: 0 A, to: 1.5 A, step: 0.01 A}, distributions: false, file: mrd/core_volume.csv}
  - {name: mrd_pressure, type: mrd, block: mrd_l, orbit: {eccentricity: 0.6 mm, whirl: 350 rad/s},
     current: [0 A, 0.5 A, 2 A, 3 A], file: mrd/pressure.csv}
  - {name: mrd_p0, type: mrd, block: mrd_l, orbit: {eccentricity: 0.6 mm, whirl: 350 rad/s},
     current: [0 A], distributions: false, file: mrd/p0.csv}
  - {name: mrd_p05, type: mrd, block: mrd_l, orbit: {eccentricity: 0.6 mm, whirl: 350 rad/s},
     current: [0.5 A], distributions: false, file: mrd/p05.csv}
  - {name: mrd_p2, type: mrd, block: mrd_l, orbit: {eccentricity: 0.6 mm, whirl: 350 rad/s},
     current: [2 A], distributions: false, file: mrd/p2.csv}
  - {name: mrd_yield, type: mrd, block: mrd_l, orbit: {eccentricity_ratio: 0.6, whirl: 350 rad/s},
     current: [0.03 A, 0.5 A, 1 A, 1.5 A], angles: [90 deg], file: mrd/yield_surfaces.csv}
  - {name: mrd_eccentricity, type: mrd, block: mrd_l, orbit: {whirl: 350 rad/s},
     eccentricity_ratio: {from: 0.4, to: 0.9, step: 0.025}, current: 0.5 A, distributions: false,
     file: mrd/eccentricity_sweep.csv}
  # --- The rotor system (paper Sec. 3.2): time domain.
  - {name: steady, type: transient, speed: $speed, t_stop: 100 rev, dt_out: 0.2 ms,
     outputs: [disc.x, disc.y, brg_l.fx, brg_l.fy, brg_l.contacts, mrd_l.fx, mrd_l.fy,
               mrd_l.ecc_ratio, ring_l.x, ring_l.y], file: rotor/steady.csv}
  # Fig. 12 (omega_c and A_Pc vs current) and Fig. 13 (orbit, spectrum, Poincare section at omega_c):
  # a speed sweep with continuation at each current, refined near the peak, with the peak's files.
  - name: fig12
    type: parameter_sweep
    parameter: I
    values: {from: 0 A, to: 0.6 A, step: $I_step}
    file: rotor/fig12.csv
    analysis: {name: wc_sweep, type: sweep, speed: {from: 350 rad/s, to: 850 rad/s, step: $sweep_step},
               refine_step: $refine, settle: $settle, record: $record, node: [disc.x, disc.y],
               outputs: [mrd_l.ecc_ratio, brg_l.fx], at_peak: true, file: sweep.csv}
  # Fig. 12 again, from continuation of periodic orbits (issue 13, docs/periodic.md): at each
  # current the period-1 orbit is continued in the speed over the resonance band, with its Floquet
  # multipliers (stability) and the refined branch maximum as omega_c and A_Pc. A strict period-1
  # orbit needs the ball-bearing cage averaged (`cage: averaged`); the time-marching fig12 above keeps
  # the rotating cage and is the cross-check (their difference: the cage model, docs/paper-reproduction.md).
  - name: fig12c
    type: parameter_sweep
    parameter: I
    values: {from: 0 A, to: 0.6 A, step: $I_step}
    set: {brg_l.cage: averaged, brg_r.cage: averaged}
    file: rotor/fig12_continuation.csv
    analysis: {name: co, type: continuation, from: $c_from, to: $c_to, node: [disc.x, disc.y]}
