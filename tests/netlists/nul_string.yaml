# A "\0" escape would cut the string silently (issue 19 item 6, from
# /work/shared/trials/hostile-input/nul_escape_*.yaml): refused where it is.
# needs: mass.point2
netlist: 1
parameters:
  c: "50 N*s/m\0garbage"
blocks:
  - {name: m, type: mass.point2, params: {mass: 1 kg}}
analyses:
  - {name: modes, type: modal, file: "jeff\0cott.csv", speeds: [1 rad/s]}
