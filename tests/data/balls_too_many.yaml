# bearing.ball balls has an upper bound (issue 19 item 2, from
# /work/shared/trials/hostile-input/balls_1e9.yaml: 1e9 balls took > 60 s in check).
# Used by tests/test_cli.c test_check_bounds.
netlist: 1
blocks:
  - {name: shaft, type: shaft.timoshenko, params: {length: 0.6 m, diameter: 50 mm, segments: 1, E: 210 GPa, poisson: 0.3, rho: 7850 kg/m^3}}
  - {name: brg, type: bearing.ball, params: {balls: 1000000000, r_inner: 59.2 mm, r_outer: 70.9 mm, contact_stiffness: 1.33e10 N/m^1.5, clearance: 30 um}}
  - {name: ring, type: mass.point2, params: {mass: 0.23 kg}}
  - {name: cage, type: spring.squirrel_cage, params: {stiffness: 1e7 N/m}}
connections:
  - [shaft.n0, brg.inner]
  - [brg.outer, ring.p, cage.a]
  - [ground, cage.b, shaft.n1]
