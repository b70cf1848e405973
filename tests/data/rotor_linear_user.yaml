# From the new user's trial netlist rotor_linear.yaml (issue 12), without its analyses.
netlist: 1
title: Two-disc 1 m steel rotor on linear bearings (newcomer test)
parameters:
  E: 210 GPa
  rho: 7850 kg/m^3
  kb: 1e7 N/m
  cb: 500 N*s/m
  speed: 300 rad/s
blocks:
  # 10 elements, nodes at 1/3 and 2/3 span (n3 and n7): 3 x 1/9 m, 4 x 1/12 m, 3 x 1/9 m
  - name: shaft
    type: shaft.timoshenko
    params:
      E: $E
      poisson: 0.3
      rho: $rho
      sections:
        - {length: 0.111111111 m, diameter: 50 mm}
        - {length: 0.111111111 m, diameter: 50 mm}
        - {length: 0.111111111 m, diameter: 50 mm}
        - {length: 0.083333333 m, diameter: 50 mm}
        - {length: 0.083333333 m, diameter: 50 mm}
        - {length: 0.083333333 m, diameter: 50 mm}
        - {length: 0.083333333 m, diameter: 50 mm}
        - {length: 0.111111111 m, diameter: 50 mm}
        - {length: 0.111111111 m, diameter: 50 mm}
        - {length: 0.111111111 m, diameter: 50 mm}
  # discs: D = 300 mm / 280 mm steel; mass given, inertias from m(3r^2+w^2)/12 and m r^2/2
  - {name: disc1, type: disc.rigid, params: {mass: 20 kg, Id: 0.1147 kg*m^2, Ip: 0.225 kg*m^2}}
  - {name: disc2, type: disc.rigid, params: {mass: 15 kg, Id: 0.0747 kg*m^2, Ip: 0.147 kg*m^2}}
  - {name: unb1, type: unbalance, params: {mass: 20 kg, eccentricity: 20 um}}
  - {name: brg_a, type: spring.linear, params: {kxx: $kb, kyy: $kb, cxx: $cb, cyy: $cb}}
  - {name: brg_b, type: spring.linear, params: {like: brg_a}}
connections:
  - [shaft.n3, disc1.at, unb1.at]
  - [shaft.n7, disc2.at]
  - [shaft.n0, brg_a.a]
  - [shaft.n10, brg_b.a]
  - [ground, brg_a.b, brg_b.b]
solver: {rtol: 1e-6, max_order: 2}
