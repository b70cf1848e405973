netlist: 1
title: Asymmetric Duffing oscillator (static load) under unbalance (period-doubling test, tests/test_continuation.c)
# m x'' + c x' + k x + k3 x^3 = m g + m_u e w^2 cos(phi): the static load m g = 32 N (gravity in x)
# moves the equilibrium to x0 = 1.6 mm, where the tangent stiffness k + 3 k3 x0^2 = 4e4 N/m gives
# w0 = 200 rad/s. Forced at w = 2 w0 the period-1 orbit loses stability by period doubling (the
# principal parametric resonance of the variational equation). The static load breaks the x -> -x
# symmetry, without which a symmetric orbit would break symmetry (+1) instead (Swift & Wiesenfeld,
# Phys. Rev. Lett. 52, 705, 1984). y: a stiff spring.linear keeps it linear and far from resonance.
parameters:
  ecc: 0.01 mm
blocks:
  - {name: disc, type: disc.rigid, params: {mass: 1 kg, Id: 1e-3 kg*m^2, Ip: 2e-3 kg*m^2}}
  - {name: unb, type: unbalance, params: {mass: 1 kg, eccentricity: $ecc}}
  - {name: damper, type: damper.linear, params: {cxx: 10 N*s/m, cyy: 10 N*s/m}}
  - {name: spring, type: spring.cubic, params: {k: 1e4 N/m, k3: 4e9 N/m^3, law: x}}
  - {name: ky, type: spring.linear, params: {kyy: 1e6 N/m}}
connections:
  - [disc.at, unb.at, damper.a, spring.a, ky.a]
  - [ground, damper.b, spring.b, ky.b]
environment:
  gravity: [32 m/s^2, 0 m/s^2]
solver:
  rtol: 1e-7
  atol: {displacement: 1e-12 m, rotation: 1e-9 rad, velocity: 1e-10 m/s, angular_velocity: 1e-6 rad/s}
