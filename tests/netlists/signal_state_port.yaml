# needs: mass.point2 spring.linear lag
# stage: model
# A signal block's state port is internal: a mechanical connection to it is an error.
netlist: 1
blocks:
  - {name: disc, type: mass.point2, params: {mass: 1 kg}}
  - {name: spr, type: spring.linear, params: {kxx: 1 N/m, kyy: 1 N/m}}
  - {name: f, type: lag, params: {tau: 1 s}}
connections: [[disc.p, spr.a, f.s], [spr.b, ground]]
signals:
  - [disc.x, f.u]
