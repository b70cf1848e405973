# Output names must stay inside -o DIR (netlist-schema §9; issue 19 item 1,
# from /work/shared/trials/hostile-input/out_file_*.yaml). Every bad name is
# reported at once; a subfolder (last entry) is allowed.
# needs: mass.point2
netlist: 1
blocks:
  - {name: m, type: mass.point2, params: {mass: 1 kg}}
analyses:
  - {name: root, type: modal, file: "/"}
  - {name: abs, type: modal, file: /dev/full}
  - {name: up, type: modal, file: ../../../escaped.csv}
  - {name: mid, type: modal, file: sub/../../x.csv}
  - {name: empty, type: modal, file: ""}
  - {name: dot, type: modal, file: "."}
  - {name: dir, type: modal, file: sub/}
  - {name: map, type: modal, file: {a: 1}}
  - {name: ok, type: modal, file: mrd/keq_ceq.csv}
