# needs: mass.point2 spring.linear lag gain
# stage: model
# An input without a default left unwired: the error points at the block and says how to wire it.
netlist: 1
blocks:
  - {name: disc, type: mass.point2, params: {mass: 1 kg}}
  - {name: spr, type: spring.linear, params: {kxx: 1 N/m, kyy: 1 N/m}}
  - {name: f, type: lag, params: {tau: 1 s}}
  - {name: g1, type: gain, params: {k: 2}}
connections: [[disc.p, spr.a], [spr.b, ground]]
signals:
  - [disc.x, f.u]
