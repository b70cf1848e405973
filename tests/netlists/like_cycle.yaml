# needs: mass.point2
netlist: 1
blocks:
  - {name: a, type: mass.point2, params: {like: c}}
  - {name: b, type: mass.point2, params: {like: a}}
  - {name: c, type: mass.point2, params: {like: b, mass: 1 kg}}
  - {name: d, type: mass.point2, params: {like: e}}
  - {name: e2, type: mass.point2, params: {mass: 1 kg}}
