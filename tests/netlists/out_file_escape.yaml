# Output names must stay inside -o DIR (netlist-schema §9; issue 19 item 1,
# from /work/shared/trials/hostile-input/out_file_*.yaml). Every bad name is
# reported at once; a subfolder (last entry) is allowed.
# needs: mass.point2
netlist: 1
blocks:
  - {name: m, type: mass.point2, params: {mass: 1 kg}}
analyses:
  - {name: root, type: modal, file: "/", speeds: [1 rad/s]}
  - {name: abs, type: modal, file: /dev/full, speeds: [1 rad/s]}
  - {name: up, type: modal, file: ../../../escaped.csv, speeds: [1 rad/s]}
  - {name: mid, type: modal, file: sub/../../x.csv, speeds: [1 rad/s]}
  - {name: empty, type: modal, file: "", speeds: [1 rad/s]}
  - {name: dot, type: modal, file: ".", speeds: [1 rad/s]}
  - {name: dir, type: modal, file: sub/, speeds: [1 rad/s]}
  - {name: map, type: modal, file: {a: 1}, speeds: [1 rad/s]}
  - {name: ok, type: modal, file: mrd/keq_ceq.csv, speeds: [1 rad/s]}
