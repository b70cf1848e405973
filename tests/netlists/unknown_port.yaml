# needs: shaft.timoshenko bearing.ball spring.linear
netlist: 1
blocks:
  - {name: shaft, type: shaft.timoshenko, params: {length: 1 m, diameter: 20 mm, segments: 4, E: 210 GPa, poisson: 0.3,
                                              rho: 7800 kg/m^3}}
  - {name: brg, type: bearing.ball, params: {balls: 8, r_inner: 10 mm, r_outer: 20 mm,
                                            contact_stiffness: 1e10 N/m^1.5, clearance: 10 um}}
  - {name: k, type: spring.linear}
connections:
  - [shaft.n0, brg.iner]
  - [shaft.n4, shaft.node1, shaft.n01, k.a]
  - [brg.outer, ground, k.c, kk.b, nodot]
