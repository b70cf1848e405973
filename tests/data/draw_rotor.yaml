netlist: 1
title: Drawing test rotor
# tests/test_draw.c: two shafts chained through a shared net (the second starts at z = 0.4 m),
# stepped, hollow and tapered sections, a disc to scale and one given by its mass, a ball bearing on a
# ring mass and a spring to ground, a damper and a spring straight to ground.
blocks:
  - name: sa
    type: shaft.timoshenko
    params: {E: 210 GPa, poisson: 0.3, rho: 7850 kg/m^3,
             sections: [{length: 100 mm, diameter: 40 mm},
                        {length: 200 mm, diameter: 60 mm, inner_diameter: 20 mm},
                        {length: 100 mm, diameter: [40 mm, 30 mm]}]}
  - name: sb
    type: shaft.timoshenko
    params: {length: 0.4 m, diameter: 30 mm, segments: 2, E: 210 GPa, poisson: 0.3,
             rho: 7850 kg/m^3}
  - {name: wheel, type: disc.rigid, params: {diameter: 250 mm, width: 40 mm, rho: 7850 kg/m^3}}
  - {name: lump, type: disc.rigid, params: {mass: 5 kg}}
  - name: brg
    type: bearing.ball
    params: {balls: 8, r_inner: 20 mm, r_outer: 30 mm, contact_stiffness: 1e10 N/m^1.5,
             clearance: 10 um}
  - {name: ring, type: mass.point2, params: {mass: 0.2 kg}}
  - {name: cage, type: spring.squirrel_cage, params: {stiffness: 1e7 N/m}}
  - {name: dmp, type: damper.linear, params: {cxx: 300 N*s/m, cyy: 300 N*s/m}}
  - {name: pin, type: spring.linear, params: {kxx: 1e8 N/m, kyy: 1e8 N/m}}
connections:
  - [sa.n3, sb.n0]
  - [sa.n2, wheel.at]
  - [sb.n1, lump.at]
  - [sa.n0, brg.inner]
  - [brg.outer, ring.p, cage.a]
  - [sb.n2, dmp.a, pin.a]
  - [ground, cage.b, dmp.b, pin.b]
analyses:
  - {name: modal, type: modal, speed: [0 rad/s], modes: 2, file: modal.csv}
