netlist: 1
title: Undamped point mass on a spring to ground (energy test, tests/test_engine.c)
# m = 1 kg, k = 1e4 N/m: w = 100 rad/s, T = 62.8 ms. No damping: the energy
# E = (k q^2 + m v^2)/2 is conserved by the exact solution.
blocks:
  - {name: m, type: mass.point2, params: {mass: 1 kg}}
  - {name: k, type: spring.linear, params: {kxx: 1e4 N/m, kyy: 1e4 N/m}}
connections:
  - [m.p, k.a]
  - [ground, k.b]
solver:
  rtol: 1e-8
  atol: {displacement: 1e-14 m, velocity: 1e-12 m/s}
