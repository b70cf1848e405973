# needs: mass.point2
netlist: 1
blocks:
  - {name: ring, type: mass.point2, params: {mass: 1 kg}}
  - {name: ring, type: mass.point2, params: {mass: 2 kg}}
  - {name: ground, type: mass.point2, params: {mass: 2 kg}}
  - {name: a.b, type: mass.point2, params: {mass: 2 kg}}
  - {type: mass.point2}
