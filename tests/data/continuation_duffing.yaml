netlist: 1
title: Duffing oscillator in x under unbalance (continuation fold tests, tests/test_continuation.c)
# A rigid disc (m = 1 kg) on a hardening spring.cubic with law x (F_x = k x + k3 x^3, the textbook
# Duffing oscillator), a light grounded damper (zeta = c / (2 sqrt(k m)) = 0.01) and an unbalance
# m_u e: in x the forcing is m_u e w^2 cos(phi). The y direction carries a stiff spring.linear
# (kyy = 1e6 N/m: its natural frequency 1005 rad/s is far from the band, and k3 y^2 stays below
# 1e-5 of its stiffness), so only x has folds. First-order harmonic balance:
#   [(k + 3/4 k3 A^2 - m w^2)^2 + (c w)^2] A^2 = (m_u e w^2)^2,
# with folds at 103.76 and 109.72 rad/s. The disc's tilts have no stiffness and stay zero.
parameters:
  ecc: 0.015 mm
blocks:
  - {name: disc, type: disc.rigid, params: {mass: 1 kg, Id: 1e-3 kg*m^2, Ip: 2e-3 kg*m^2}}
  - {name: unb, type: unbalance, params: {mass: 1 kg, eccentricity: $ecc}}
  - {name: damper, type: damper.linear, params: {cxx: 2 N*s/m, cyy: 2 N*s/m}}
  - {name: spring, type: spring.cubic, params: {k: 1e4 N/m, k3: 4e9 N/m^3, law: x}}
  - {name: ky, type: spring.linear, params: {kyy: 1e6 N/m}}
connections:
  - [disc.at, unb.at, damper.a, spring.a, ky.a]
  - [ground, damper.b, spring.b, ky.b]
solver:
  rtol: 1e-7
  atol: {displacement: 1e-12 m, rotation: 1e-9 rad, velocity: 1e-10 m/s, angular_velocity: 1e-6 rad/s}
