netlist: 1
title: An oscillator that IDA cannot integrate in 10 steps (max_steps test, guarded)
blocks:
  - {name: m, type: mass.point2, params: {mass: 1 kg}}
  - {name: k, type: spring.linear, params: {kxx: 1e4 N/m, kyy: 1e4 N/m, cxx: 1 N*s/m}}
connections:
  - [m.p, k.a]
  - [ground, k.b]
solver:
  max_steps: 10
environment: {gravity: [0, -9.81 m/s^2]}
analyses:
  - {name: never, type: transient, speed: 100 rad/s, t_stop: 1 s, dt_out: 1 ms,
     outputs: [m.x], file: never.csv}
