# needs: mass.point2
netlist: 1
title: a misspelt top-level key
blokcs:
  - {name: m, type: mass.point2, params: {mass: 1 kg}}
analyses: []
