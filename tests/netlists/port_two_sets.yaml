# needs: mass.point2 spring.linear
netlist: 1
blocks:
  - {name: ring, type: mass.point2, params: {mass: 1 kg}}
  - {name: k, type: spring.linear, params: {kxx: 1e6 N/m}}
connections:
  - [ring.p, k.a]
  - [k.b, ground]
  - [ground, k.a]
  - [ring.p, ring.p]
  - []
