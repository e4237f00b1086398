name: corridor
size: [20, 6]
walls:
  - {from: [0, 0], to: [20, 0], height: 2.0, color: beige}
  - {from: [0, 2], to: [20, 2], height: 2.0, color: beige}
  - {from: [0, 0], to: [0, 2], height: 2.0, color: cream}
  - {from: [20, 0], to: [20, 2], height: 2.0, color: cream}
  - {from: [12, 2], to: [12, 6], height: 2.0, color: cream}
  - {from: [12, 6], to: [16, 6], height: 2.0, color: cream}
  - {from: [16, 6], to: [16, 2], height: 2.0, color: cream}
doors:
  - {at: [14, 2], width: 0.9}
robots:
  - {name: r0, model: p3at, pose: [1.0, 1.0, 0]}
landmarks:
  - {at: [15.0, 2.0], facing_deg: -90, radius: 0.1, spacing: 0.3, height: 1.0, color: blue}
