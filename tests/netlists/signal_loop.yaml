# needs: mass.point2 spring.linear lag gain sum
# stage: model
# An algebraic loop: direct feedthrough around g1 -> s -> g2 -> g1 with no state between,
# named block by block (the lag f feeds the loop but is not on it).
netlist: 1
blocks:
  - {name: disc, type: mass.point2, params: {mass: 1 kg}}
  - {name: spr, type: spring.linear, params: {kxx: 1 N/m, kyy: 1 N/m}}
  - {name: f, type: lag, params: {tau: 1 s}}
  - {name: g1, type: gain, params: {k: 2}}
  - {name: g2, type: gain, params: {k: 3}}
  - {name: s, type: sum, params: {ka: 1, kb: 1}}
connections: [[disc.p, spr.a], [spr.b, ground]]
signals:
  - [disc.x, f.u]
  - [f.out, s.a]
  - [g1.out, s.b]
  - [s.out, g2.u]
  - [g2.out, g1.u]
