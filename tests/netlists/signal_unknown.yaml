# needs: mass.point2 spring.linear lag gain
# stage: model
# Unknown signal names in signals: each with its did-you-mean (a block, a reserved source, a
# block's signal, a block's input with the list of its inputs, a destination block).
netlist: 1
blocks:
  - {name: disc, type: mass.point2, params: {mass: 1 kg}}
  - {name: spr, type: spring.linear, params: {kxx: 1 N/m, kyy: 1 N/m}}
  - {name: f, type: lag, params: {tau: 1 s}}
  - {name: g1, type: gain, params: {k: 2}}
  - {name: g2, type: gain, params: {k: 3}}
connections: [[disc.p, spr.a], [spr.b, ground]]
signals:
  - [dsc.x, f.u]
  - [tme, g1.u]
  - [g1.ot, g2.u]
  - [disc.y, f.v]
  - [f.out, g3.u]
