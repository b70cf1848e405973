# needs: mass.point2
netlist: 1
blocks:
  - {name: m, type: mass.point2, params: {mass: 1 kg}}
analyses:
  - {name: run, type: transeint}
  - {name: run, type: modal, speeds: [1 rad/s]}
  - {type: sweep, speed: [1 rad/s], node: [m.x, m.y]}
  - [not, a, map]
