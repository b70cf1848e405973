# needs: mass.point2
netlist: 1
blocks:
  - name: m
    type: mass.point2
    params: {mass: 1 kg, mass: 2 kg}
    name: m2
solver:
  rtol: 1e-6
solver: {}
