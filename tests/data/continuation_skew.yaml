netlist: 1
title: Jeffcott rotor with skew-symmetric cross-coupling q (Neimark-Sacker test, tests/test_continuation.c)
# m z'' + c z' + (k - i q) z = m_u e w^2 e^{i phi}, z = x + i y (kxy = q, kyx = -q, `-$q` the negated
# parameter). The free motion's roots s of m s^2 + c s + k - i q = 0 reach the imaginary axis,
# s = i w_n, at q = c w_n = 1000 N/m (w_n = sqrt(k/m) = 100 rad/s): there the pair of Floquet
# multipliers exp(s T), exp(conj(s) T) of the forced orbit crosses the unit circle. The disc's tilts
# have no stiffness and stay zero.
parameters:
  q: 0 N/m
blocks:
  - {name: disc, type: disc.rigid, params: {mass: 1 kg, Id: 1e-3 kg*m^2, Ip: 2e-3 kg*m^2}}
  - {name: unb, type: unbalance, params: {mass: 1 kg, eccentricity: 0.1 mm}}
  - {name: damper, type: damper.linear, params: {cxx: 10 N*s/m, cyy: 10 N*s/m}}
  - {name: spring, type: spring.linear, params: {kxx: 1e4 N/m, kyy: 1e4 N/m, kxy: $q, kyx: -$q}}
connections:
  - [disc.at, unb.at, damper.a, spring.a]
  - [ground, damper.b, spring.b]
solver:
  rtol: 1e-8
  atol: {displacement: 1e-12 m, rotation: 1e-9 rad, velocity: 1e-10 m/s, angular_velocity: 1e-6 rad/s}
