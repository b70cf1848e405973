netlist: 1
title: A rigid disc on linear springs with a damper and an unbalance, no solver keys (test_solver_auto)
# The closed form is exact here (no shaft): |X| = m_u e w^2 / |k - m w^2 + i c w| with m = 10 kg,
# k = 1e6 N/m (w_n = 316.23 rad/s), c = 253 N s/m (zeta = 0.040); m_u = 10 kg adds no mass (the
# unbalance block is a force). The disc's rotations are free (no stiffness): they stay at rest.
parameters:
  ecc: 0.1 mm
blocks:
  - {name: disc, type: disc.rigid, params: {mass: 10 kg, Id: 0.05 kg*m^2, Ip: 0.1 kg*m^2}}
  - {name: unb, type: unbalance, params: {mass: 10 kg, eccentricity: $ecc}}
  - {name: damper, type: damper.linear, params: {cxx: 253 N*s/m, cyy: 253 N*s/m}}
  - {name: spring, type: spring.linear, params: {kxx: 1e6 N/m, kyy: 1e6 N/m}}
connections:
  - [disc.at, unb.at, damper.a, spring.a]
  - [ground, damper.b, spring.b]
