netlist: 1
title: Seed paper rotor (Wang et al. 2019, Sec. 3.2) on isotropic linear supports
# Shaft D_s = 50 mm, L_s = 0.6 m, 10 Timoshenko elements, E = 210 GPa, nu = 0.4 (as printed),
# kappa = 0.9, rho = 7850 kg/m^3; solid disc D_d = 0.4 m, B_d = 30 mm at mid-span (29.594 kg);
# unbalance m_d e with e = 0.15 mm; supports k = 1e7 N/m, c = 400 N s/m at both shaft ends.
parameters:
  rho: 7850 kg/m^3
  k_support: 1e7 N/m
  c_support: 400 N*s/m
  speed: 500 rad/s
blocks:
  - name: shaft
    type: shaft.timoshenko
    params: {length: 0.6 m, diameter: 50 mm, segments: 10, E: 210 GPa, poisson: 0.4, rho: $rho,
             shear_coefficient: 0.9}
  - {name: disc, type: disc.rigid, params: {diameter: 0.4 m, width: 30 mm, rho: $rho}}
  - {name: unb, type: unbalance, params: {mass: 29.594 kg, eccentricity: 0.15 mm}}
  - name: support_l
    type: spring.linear
    params: {kxx: $k_support, kyy: $k_support, cxx: $c_support, cyy: $c_support}
  - {name: support_r, type: spring.linear, params: {like: support_l}}
connections:
  - [shaft.n5, disc.at, unb.at]
  - [shaft.n0, support_l.a]
  - [shaft.n10, support_r.a]
  - [ground, support_l.b, support_r.b]
solver:
  rtol: 1e-6
  # BDF orders above 2 are held at ~1.7 us steps by the undamped high shaft modes
  # (physics-spec §6 item 3); order 2 is A-stable: bench/bench_transient measures both.
  max_order: 2
analyses:
  - {name: steady, type: transient, speed: $speed, t_stop: 200 rev, dt_out: 0.1 ms,
     outputs: [disc.x, disc.y, support_l.fx, support_l.fy], file: steady.csv}
  - {name: campbell, type: modal, speed: {from: 0 rad/s, to: 3000 rad/s, step: 10 rad/s}, modes: 8,
     mode_shapes: false, file: modal.csv}
  - {name: bode, type: unbalance_response, speed: {from: 10 rad/s, to: 3000 rad/s, step: 1 rad/s},
     outputs: [disc.at.x, shaft.n0.x], file: unbalance.csv}
