netlist: 1
title: Jeffcott rotor for the engine tests (closed form in tests/test_engine.c)
# Disc at mid-span of a slender, nearly massless Timoshenko shaft on stiff pinned supports, a
# grounded damper at the disc and an unbalance. The tests read every number back from the model
# (rd_block_param), so this file may change; keep the shaft nearly massless (rho) and symmetric.
#   1/k = L^3/(48 E I) + L/(4 kappa G A) + 1/(2 k_pin),  kappa = 6(1+nu)/(7+6nu) (Cowper),
#   |X| = m_u e w^2 / sqrt((k - m w^2)^2 + (c w)^2),    lag = atan2(c w, k - m w^2).
# Here k = 6.311e5 N/m, m = 10 kg (the shaft: 1.6e-7 kg): w_n = 251.2 rad/s; c = 200 N s/m: zeta = 0.0398.
parameters:
  c: 200 N*s/m
  ecc: 0.1 mm
blocks:
  - name: shaft
    type: shaft.timoshenko
    params: {length: 0.5 m, diameter: 20 mm, segments: 2, E: 210 GPa, poisson: 0.3,
             rho: 1e-3 kg/m^3}
  - {name: disc, type: disc.rigid, params: {mass: 10 kg, Id: 0.05 kg*m^2, Ip: 0.1 kg*m^2}}
  - {name: unb, type: unbalance, params: {mass: 10 kg, eccentricity: $ecc}}
  - {name: damper, type: damper.linear, params: {cxx: $c, cyy: $c}}
  - {name: pin_l, type: spring.linear, params: {kxx: 1e10 N/m, kyy: 1e10 N/m}}
  - {name: pin_r, type: spring.linear, params: {like: pin_l}}
connections:
  - [shaft.n1, disc.at, unb.at, damper.a]
  - [shaft.n0, pin_l.a]
  - [shaft.n2, pin_r.a]
  - [ground, damper.b, pin_l.b, pin_r.b]
solver:
  rtol: 1e-8
  # BDF5 kept on purpose (the automatic choice would be 2 for the undamped rotations): the
  # tolerances of tests/test_analyses.c and test_engine.c are derived from its global error.
  max_order: 5
  # Tight on translations (|X| >= 5e-5 m in the tests, so rtol dominates), loose on the
  # rotations: the end slopes of the nearly massless shaft are undamped modes far above 1e7
  # rad/s, and tight absolute tolerances on them trap BDF in tiny steps (physics-spec §6
  # item 3); by symmetry they do not enter the disc's translational response.
  atol: {displacement: 1e-13 m, rotation: 1e-9 rad, velocity: 1e-10 m/s, angular_velocity: 1e-6 rad/s}
