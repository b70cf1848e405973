netlist: 1
title: Two-bearing steel shaft with a disc at a third of the span - static and frequency response
# A 1.2 m, 60 mm steel shaft (ROSS's steel: E = 211 GPa, rho = 7810 kg/m^3; nu = 0.3) in
# 12 elements on two damped elastic bearings, a 50 kg disc at z = 0.4 m, under gravity.
#   static: the deflection line, the bearing reactions (summary.json brg_l.reaction_y ...),
#           the shear force and bending moment diagrams (docs/static.md);
#   frequency_response: the receptance of the disc to a vertical force, at rest and at
#           3000 rpm, Bode and polar plots (docs/frequency-response.md).
# tests/test_static.c checks the same beam against the Timoshenko closed forms.
blocks:
  - name: shaft
    type: shaft.timoshenko
    params: {length: 1.2 m, diameter: 60 mm, segments: 12, E: 211 GPa, poisson: 0.3,
             rho: 7810 kg/m^3}
  - {name: disc, type: disc.rigid, params: {mass: 50 kg, Id: 0.4 kg*m^2, Ip: 0.8 kg*m^2}}
  - {name: brg_l, type: spring.linear, params: {kxx: 2e7 N/m, kyy: 2e7 N/m, cxx: 2e4 N*s/m,
                                                 cyy: 2e4 N*s/m}}
  - {name: brg_r, type: spring.linear, params: {like: brg_l}}
connections:
  - [shaft.n4, disc.at]
  - [shaft.n0, brg_l.a]
  - [shaft.n12, brg_r.a]
  - [ground, brg_l.b, brg_r.b]
environment: {gravity: [0, -9.81 m/s^2]}
analyses:
  - {name: static, type: static, file: static.csv}
  - {name: frf, type: frequency_response, input: disc.at.y, outputs: [disc.at.y, disc.at.x],
     speed: [0 rpm, 3000 rpm], frequency: {from: 20 rad/s, to: 1000 rad/s, step: 1 rad/s},
     file: frf.csv}
