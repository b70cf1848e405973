# From the new user's trial netlist rotor_mrd.yaml (issue 12) without the MRD and its analyses.
netlist: 1
title: Two-disc rotor, right end on a ball bearing + squirrel cage (no MRD), under gravity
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
  # right support: 6210-like ball bearing -> outer ring (mass) -> squirrel cage || MRD -> ground
  - name: brg_b
    type: bearing.ball
    params: {balls: 10, r_inner: 28.65 mm, r_outer: 41.35 mm, contact_stiffness: 1e10 N/m^1.5,
             clearance: 10 um}
  - {name: ce_b, type: damper.linear, params: {cxx: 200 N*s/m, cyy: 200 N*s/m}}
  - {name: ring_b, type: mass.point2, params: {mass: 0.3 kg}}
  - {name: cage_b, type: spring.squirrel_cage, params: {stiffness: 1e7 N/m}}
connections:
  - [shaft.n3, disc1.at, unb1.at]
  - [shaft.n7, disc2.at]
  - [shaft.n0, brg_a.a]
  - [shaft.n10, brg_b.inner, ce_b.a]
  - [brg_b.outer, ring_b.p, cage_b.a]
  - [ground, brg_a.b, ce_b.b, cage_b.b]
environment: {gravity: [0, -9.81 m/s^2]}
