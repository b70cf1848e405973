# needs: mass.point2 spring.linear
# stage: model
# A spring from a mass to a node with neither mass nor damping: the error names the net at the
# connections line where its first port is written (it had no place, issue 19 item 5).
netlist: 1
blocks:
  - {name: m, type: mass.point2, params: {mass: 1 kg}}
  - {name: k1, type: spring.linear, params: {kxx: 1e4 N/m, kyy: 1e4 N/m}}
  - {name: k2, type: spring.linear, params: {kxx: 1e4 N/m, kyy: 1e4 N/m}}
connections:
  - [m.p, k1.a]
  - [k1.b, k2.a]
  - [ground, k2.b]
