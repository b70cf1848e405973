netlist: 1
blocks:
  - {name: m, type: mass.point2, params: {mass: [1 kg, 2 kg}}
