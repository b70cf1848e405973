netlist: 1
# A small linear rotor for tests/report/browser.sh: the seed paper's shaft and disc on
# linear supports (as examples/linear/paper_rotor_linear.yaml), with short analyses so that
# the report of all three kinds of result is written in about a second.
title: Report test rotor - paper shaft and disc on linear supports
parameters:
  rho: 7850 kg/m^3
  k_support: 1e7 N/m
  c_support: 400 N*s/m
  speed: 500 rad/s
blocks:
  - name: shaft
    type: shaft.timoshenko
    params: {length: 0.6 m, diameter: 50 mm, segments: 6, E: 210 GPa, poisson: 0.4, rho: $rho,
             shear_coefficient: 0.9}
  - {name: disc, type: disc.rigid, params: {diameter: 0.4 m, width: 30 mm, rho: $rho}}
  - {name: unb, type: unbalance, params: {mass: 29.594 kg, eccentricity: 0.15 mm}}
  - name: support_l
    type: spring.linear
    params: {kxx: $k_support, kyy: $k_support, cxx: $c_support, cyy: $c_support}
  - {name: support_r, type: spring.linear, params: {like: support_l}}
connections:
  - [shaft.n3, disc.at, unb.at]
  - [shaft.n0, support_l.a]
  - [shaft.n6, support_r.a]
  - [ground, support_l.b, support_r.b]
solver:
  rtol: 1e-5
  max_order: 2
analyses:
  - {name: steady, type: transient, speed: $speed, t_stop: 40 rev, dt_out: 0.2 ms,
     outputs: [disc.x, disc.y, support_l.fx], file: steady.csv}
  - {name: campbell, type: modal, speed: {from: 0 rad/s, to: 3000 rad/s, step: 100 rad/s}, modes: 6,
     mode_shapes: false, file: modal.csv}
  - {name: bode, type: unbalance_response, speed: {from: 10 rad/s, to: 3000 rad/s, step: 20 rad/s},
     outputs: [disc.at.x, shaft.n0.x], file: unbalance.csv}
