# needs: spring.linear bearing.ball
netlist: 1
blocks:
  - {name: k, type: spring.lnear, params: {}}
  - {name: b, type: bearing.balls}
  - {name: z, type: warp.drive}
