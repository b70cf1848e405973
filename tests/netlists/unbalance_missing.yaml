# needs: mass.point2 spring.linear damper.linear
# stage: model
# unbalance_response on a model without an unbalance: an error of check (it passed check and
# failed in run, issue 19 item 5).
netlist: 1
blocks:
  - {name: m, type: mass.point2, params: {mass: 1 kg}}
  - {name: k, type: spring.linear, params: {kxx: 1e4 N/m, kyy: 1e4 N/m}}
  - {name: c, type: damper.linear, params: {cxx: 10 N*s/m, cyy: 10 N*s/m}}
connections:
  - [m.p, k.a, c.a]
  - [ground, k.b, c.b]
analyses:
  - {name: ub, type: unbalance_response, speed: [10 rad/s], outputs: [m.x]}
