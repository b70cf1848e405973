netlist: 1
title: Oil whirl - a rigid rotor on plain journal bearings, below and above its stability threshold
# One journal of a symmetric 800 kg rigid rotor on two short plain bearings (its cylindrical mode):
# 400 kg on a D = 100 mm, L = 50 mm, c = 0.1 mm bearing with 20 mPa*s oil, under gravity.
# The linear stability threshold of the short pi-film bearing's closed-form coefficients (Routh-Hurwitz
# on det(M s^2 + C s + K), tests/test_journal.c) is 803.085 rad/s at eps = 0.3616; the modal analysis
# shows the whirl mode's log decrement crossing zero there at a whirl frequency close to half the spin
# speed, and the two transients from rest at the bearing centre settle onto the equilibrium at 0.85 of
# it and spiral out into the half-frequency whirl at 1.15 of it (docs/bearings.md, "Oil whirl").
parameters:
  below: 682.6 rad/s     # 0.85 x 803.085
  above: 923.5 rad/s     # 1.15 x 803.085
  t_stop: 1.5 s
environment: {gravity: [0, -9.81 m/s^2]}
blocks:
  - {name: rotor, type: mass.point2, params: {mass: 400 kg}}
  - name: brg
    type: bearing.journal
    params: {diameter: 100 mm, length: 50 mm, clearance: 0.1 mm, viscosity: 20 mPa*s}
connections:
  - [rotor.p, brg.journal]
  - [ground, brg.housing]
solver:
  rtol: 1e-7
  atol: {displacement: 1e-10 m, velocity: 1e-7 m/s}
analyses:
  - {name: modal, type: modal, speed: {from: 400 rad/s, to: 1200 rad/s, step: 20 rad/s}, modes: 2,
     file: modal.csv}
  - {name: below, type: transient, speed: $below, t_stop: $t_stop, dt_out: 0.2 ms,
     outputs: [rotor.x, rotor.y, brg.ecc_ratio], file: below.csv}
  - {name: above, type: transient, speed: $above, t_stop: $t_stop, dt_out: 0.2 ms,
     outputs: [rotor.x, rotor.y, brg.ecc_ratio], file: above.csv}
