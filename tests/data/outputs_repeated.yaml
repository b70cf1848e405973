# Repeated outputs are an error (issue 19 item 2); the Jeffcott of
# /work/shared/trials/hostile-input/out_file_dot.yaml. Used by tests/test_cli.c test_check_bounds.
netlist: 1
title: Jeffcott rotor - disc at mid-span of a slender, nearly massless shaft on stiff pinned supports
# The closed-form case (tests/test_jeffcott.c):
#   1/k = L^3/(48 E I) + L/(4 kappa G A) + 1/(2 k_s),  m = disc mass,
#   |X| = m_u e w^2 / sqrt((k - m w^2)^2 + (c w)^2),  lag = atan2(c w, k - m w^2).
# With these numbers (Cowper kappa = 0.886) k = 6.311e5 N/m, m = 10 kg: sqrt(k/m) = 251.2 rad/s.
parameters:
  speed: 200 rad/s
  c: 50 N*s/m
blocks:
  - name: shaft
    type: shaft.timoshenko
    params: {length: 0.5 m, diameter: 20 mm, segments: 2, E: 210 GPa, poisson: 0.3,
             rho: 1 kg/m^3}           # nearly massless: the closed form has the disc mass only
  - {name: disc, type: disc.rigid, params: {mass: 10 kg, Id: 0.05 kg*m^2, Ip: 0.1 kg*m^2}}
  - {name: unb, type: unbalance, params: {mass: 10 kg, eccentricity: 0.1 mm}}
  - {name: damper, type: damper.linear, params: {cxx: $c, cyy: $c}}
  - {name: pin_l, type: spring.linear, params: {kxx: 1e10 N/m, kyy: 1e10 N/m}}
  - {name: pin_r, type: spring.linear, params: {like: pin_l}}
connections:
  - [shaft.n1, disc.at, unb.at, damper.a]
  - [shaft.n0, pin_l.a]
  - [shaft.n2, pin_r.a]
  - [ground, damper.b, pin_l.b, pin_r.b]
solver:
  rtol: 1e-7
  atol: {displacement: 1e-10 m, rotation: 1e-9 rad, velocity: 1e-7 m/s, angular_velocity: 1e-6 rad/s}
analyses:
  - {name: steady, type: transient, speed: $speed, t_stop: 0.3 s, dt_out: 0.5 ms,
     outputs: [disc.x, disc.y, disc.x, damper.fx, disc.y], file: jeffcott.csv}
