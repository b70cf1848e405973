# needs: mass.point2
netlist: 2
blocks:
  - {name: m, type: mass.point2, params: {mass: 1 kg}}
