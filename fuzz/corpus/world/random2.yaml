# random world, seed 2
name: random-2
size: [20.000, 4.743]
walls:
  - {from: [0.000, 3.000], to: [20.000, 3.000], color: beige}
  - {from: [0.000, 4.743], to: [20.000, 4.743], color: beige}
  - {from: [0.000, 3.000], to: [0.000, 4.743], color: cream}
  - {from: [20.000, 3.000], to: [20.000, 4.743], color: cream}
  - {from: [6.656, 3.000], to: [6.656, 0.000], color: cream}
  - {from: [6.656, 0.000], to: [10.656, 0.000], color: cream}
  - {from: [10.656, 0.000], to: [10.656, 3.000], color: cream}
doors:
  - {at: [8.656, 3.000], width: 1.049}
robots:
  - {name: r0, model: p3at, pose: [1.000, 3.872, 0]}
