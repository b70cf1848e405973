netlist: 1
title: Jeffcott rotor on a radial cubic spring (jump tests, tests/test_analyses.c)
# A rigid disc (m = 1 kg) on a hardening spring.cubic to ground, a grounded damper and an
# unbalance m_u e. With law radial the synchronous orbit is an exact circle of radius R,
#   [(k + k3 R^2) - m w^2]^2 R^2 + (c w R)^2 = (m_u e w^2)^2,
# here w_n = 100 rad/s, zeta = c / (2 sqrt(k m)) = 0.05; the cubic in R^2 has three positive roots
# (coexisting branches) for 115.5 < w < 129.5 rad/s. The disc's
# tilts have no stiffness and no load; they stay zero.
parameters:
  k3: 4e9 N/m^3
  ecc: 0.1 mm
blocks:
  - {name: disc, type: disc.rigid, params: {mass: 1 kg, Id: 1e-3 kg*m^2, Ip: 2e-3 kg*m^2}}
  - {name: unb, type: unbalance, params: {mass: 1 kg, eccentricity: $ecc}}
  - {name: damper, type: damper.linear, params: {cxx: 10 N*s/m, cyy: 10 N*s/m}}
  - {name: spring, type: spring.cubic, params: {k: 1e4 N/m, k3: $k3}}
connections:
  - [disc.at, unb.at, damper.a, spring.a]
  - [ground, damper.b, spring.b]
solver:
  rtol: 1e-7
  atol: {displacement: 1e-12 m, rotation: 1e-9 rad, velocity: 1e-10 m/s, angular_velocity: 1e-6 rad/s}
