netlist: 1
title: Semi-active control of the paper rotor through its critical speed
# The rotor of examples/paper/rotor_mrd.yaml (its blocks and connections, copied) run up from
# 300 to 800 rad/s through its critical speed (about 480 rad/s, Campbell of the paper run) with the
# current of both MR dampers driven through `signals:` (docs/control.md):
#   mix = k_sched sched(omega) + k_fb coil.current + I_const   ->  mrd_l.current, mrd_r.current
# and five ways to drive it, each an analysis below: 0 A and constant currents (I_const), a speed
# schedule (the source.table `sched`: 0.4 A from 450 to 520 rad/s), on-off feedback on the disc
# amplitude (envelope -> onoff -> coil.rl, the coil's current), and the schedule current_schedule
# optimises (4 knots). docs/control.md, "The paper rotor through its critical speed", has the
# measured results and the command. The run-up is fast (2000 rad/s^2) so that the whole study
# (about 60 run-ups, most of them current_schedule's) takes about a minute.
parameters:
  rate: 2000 rad/s^2  # run-up acceleration: 0.25 s from 300 to 800 rad/s (docs/control.md)
  I_const: 0          # [A] constant part of the current
  k_sched: 0          # 1: the speed schedule `sched` drives the current
  k_fb: 0             # 1: the on-off feedback drives it
  A_on: 2e-4          # [m] on-off: switch on when the disc amplitude rises through it ...
  A_off: 1.5e-4       # [m] ... and off when it falls through this
  V_on: 0             # [V] coil voltage when on (the onoff analysis sets 0.8: 0.4 A through 2 Ohm)
  rho: 7850 kg/m^3
  rtol: 1e-4
  evals: 40           # current_schedule's budget of run-ups
  sched_tol: 1e-3     # current_schedule's tolerance (golden section and simplex; make run: 1e-2)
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
    params: {length: 50 mm, radius: 75 mm, clearance: 1 mm, coil_turns: 100,
             fluid: {file: ../fluids/sg_mrf2035.yaml}}
  - {name: mrd_r, type: mrd.squeeze_film, params: {like: mrd_l}}
  # --- the control: the damper current is mix = k_sched sched(omega) + k_fb coil.i + I_const
  - name: sched
    type: source.table
    params: {of: speed, points: [[300 rad/s, 0], [420 rad/s, 0], [450 rad/s, 0.4], [520 rad/s, 0.4],
                                 [560 rad/s, 0], [800 rad/s, 0]]}
  - {name: i0, type: constant, params: {value: $I_const}}
  - {name: env, type: envelope, params: {tau: 20 ms}}
  - {name: sw, type: onoff, params: {on: $A_on, off: $A_off, high: $V_on}}
  - {name: coil, type: coil.rl, params: {inductance: 50 mH, resistance: 2 Ohm}}
  - {name: mix, type: sum, params: {ka: $k_sched, kb: $k_fb, kc: 1}}
connections:
  - [shaft.n5, disc.at, unb.at]
  - [shaft.n0, brg_l.inner, ce_l.a]
  - [shaft.n10, brg_r.inner, ce_r.a]
  - [brg_l.outer, ring_l.p, cage_l.a, mrd_l.journal]
  - [brg_r.outer, ring_r.p, cage_r.a, mrd_r.journal]
  - [ground, ce_l.b, ce_r.b, cage_l.b, cage_r.b, mrd_l.housing, mrd_r.housing]
signals:
  - [disc.x, env.x]
  - [disc.y, env.y]
  - [env.amplitude, sw.u]
  - [sw.out, coil.u]
  - [sched.out, mix.a]
  - [coil.current, mix.b]
  - [i0.out, mix.c]
  - [mix.out, mrd_l.current, mrd_r.current]
solver:
  rtol: $rtol
  atol: {displacement: 1e-9 m, rotation: 1e-8 rad, velocity: 1e-6 m/s, angular_velocity: 1e-5 rad/s}
  max_order: 2
analyses:
  # 0 A and constant currents: the best constant is the one with the smallest peak
  - {name: constant, type: parameter_sweep, parameter: I_const, values: [0, 0.1, 0.2, 0.3, 0.4, 0.6],
     point_results: [peak_amplitude, peak_speed, time_above_limit, current_max_mrd_l, current_rms_mrd_l, coil_energy_coil, support_force_max_cage_l, support_force_max_mrd_l], file: constant.csv,
     analysis: {type: runup, speed: {from: 300 rad/s, to: 800 rad/s, rate: $rate}, node: [disc.x, disc.y], limit: 0.2 mm, outputs: [mix.out, env.amplitude], file: runup.csv}}
  # the speed schedule `sched`
  - {name: schedule, type: parameter_sweep, parameter: k_sched, values: [1], point_results: [peak_amplitude, peak_speed, time_above_limit, current_max_mrd_l, current_rms_mrd_l, coil_energy_coil, support_force_max_cage_l, support_force_max_mrd_l],
     file: schedule.csv, analysis: {type: runup, speed: {from: 300 rad/s, to: 800 rad/s, rate: $rate}, node: [disc.x, disc.y], limit: 0.2 mm, outputs: [mix.out, env.amplitude], file: runup.csv}}
  # on-off feedback on the disc amplitude
  - {name: onoff, type: parameter_sweep, parameter: k_fb, values: [1], set: {V_on: 0.8}, point_results: [peak_amplitude, peak_speed, time_above_limit, current_max_mrd_l, current_rms_mrd_l, coil_energy_coil, support_force_max_cage_l, support_force_max_mrd_l],
     file: onoff.csv, analysis: {type: runup, speed: {from: 300 rad/s, to: 800 rad/s, rate: $rate}, node: [disc.x, disc.y], limit: 0.2 mm, outputs: [mix.out, env.amplitude], file: runup.csv}}
  # the optimised schedule (the table `sched` with 4 knots on [0, 0.6] A)
  - {name: optimised, type: parameter_sweep, parameter: k_sched, values: [1],
     point_results: [J, J_zero, J_best_constant, best_constant, improvement_over_zero,
                     improvement_over_constant, knot_0, knot_1, knot_2, knot_3, peak_amplitude,
                     peak_speed, time_above_limit, current_max_mrd_l, current_rms_mrd_l,
                     support_force_max_cage_l, support_force_max_mrd_l, evaluations],
     file: optimised.csv,
     analysis: {type: current_schedule, speed: {from: 300 rad/s, to: 800 rad/s, rate: $rate},
                node: [disc.x, disc.y], table: sched, knots: 4, upper: 0.6, max_evals: $evals,
                tol: $sched_tol, limit: 0.2 mm}}
  # the five strategies side by side: envelopes and currents against speed, the metrics table
  - name: strategies
    type: control_compare
    file: strategies.csv
    current: mix.out
    cases:
      - {name: zero, label: 0 A, analysis: constant, point: 0}
      - {name: constant, label: best constant, analysis: constant, point: best}
      - {name: schedule, label: speed schedule, analysis: schedule}
      - {name: onoff, label: on-off feedback, analysis: onoff}
      - {name: optimised, label: optimised schedule, analysis: optimised, current: sched.out}
