# needs: shaft.timoshenko bearing.ball spring.linear
netlist: 1
blocks:
  - {name: shaft, type: shaft.timoshenko, params: {length: 1 m, diameter: 20 mm, segments: 4}}
  - {name: brg, type: bearing.ball}
  - {name: k, type: spring.linear}
connections:
  - [shaft.n0, brg.iner]
  - [shaft.n4, shaft.node1, shaft.n01, k.a]
  - [brg.outer, ground, k.c, kk.b, nodot]
