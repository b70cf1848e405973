# needs: mass.point2 spring.linear lag gain
# stage: model
# An input wired twice: the second wire is the error, and it names where the first one is.
netlist: 1
blocks:
  - {name: disc, type: mass.point2, params: {mass: 1 kg}}
  - {name: spr, type: spring.linear, params: {kxx: 1 N/m, kyy: 1 N/m}}
  - {name: f, type: lag, params: {tau: 1 s}}
  - {name: g1, type: gain, params: {k: 2}}
connections: [[disc.p, spr.a], [spr.b, ground]]
signals:
  - [disc.x, f.u]
  - [f.out, g1.u]
  - [time, f.u]
