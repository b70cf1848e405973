# needs: mass.point2 damper.linear
netlist: 1
title: like, $param and --set
parameters:
  c0: 400 N*s/m
  c: $c0
  m: 0.23 kg
  I: 0.3 A
blocks:
  - {name: ce_l, type: damper.linear, params: {cxx: $c, cyy: 200 N*s/m}}
  - {name: ce_r, type: damper.linear, params: {like: ce_l, cyy: 300 N*s/m}}
  - {name: ce_x, type: damper.linear, params: {like: ce_r}}
  - {name: ring, type: mass.point2, params: {mass: $m}}
connections:
  - [ring.p, ce_l.a, ce_r.a]
  - [ground, ce_l.b, ce_r.b]
environment: {gravity: [0, -9.81 m/s^2]}
solver:
  rtol: 1e-7
  atol: {displacement: 1 nm}
  linear: band
  max_step: 20 us
  max_order: 3
analyses:
  - {name: t, type: transient, speed: 500 rad/s, settle: 150 rev}
