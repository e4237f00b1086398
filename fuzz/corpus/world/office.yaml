name: office
size: [24, 14]
walls:
  - {from: [0, 0], to: [24, 0], color: cream}
  - {from: [0, 14], to: [24, 14], color: cream}
  - {from: [0, 0], to: [0, 14], color: cream}
  - {from: [24, 0], to: [24, 14], color: cream}
  - {from: [0, 6], to: [24, 6], color: beige}
  - {from: [0, 8], to: [24, 8], color: beige}
  - {from: [6, 0], to: [6, 6], color: cream}
  - {from: [6, 8], to: [6, 14], color: cream}
  - {from: [12, 0], to: [12, 6], color: cream}
  - {from: [12, 8], to: [12, 14], color: cream}
  - {from: [18, 0], to: [18, 6], color: cream}
  - {from: [18, 8], to: [18, 14], color: cream}
doors:
  - {at: [3, 6], width: 0.9}
  - {at: [3, 8], width: 1.0}
  - {at: [9, 6], width: 0.9}
  - {at: [9, 8], width: 1.0}
  - {at: [15, 6], width: 0.9}
  - {at: [15, 8], width: 1.0}
  - {at: [21, 6], width: 0.9}
  - {at: [21, 8], width: 1.0}
boxes:
  - {center: [1.5, 2], size: [0.8, 0.6], heading_deg: 20, height: 0.7, color: brown}
  - {center: [4.5, 4], size: [0.5, 0.5], heading_deg: 0, height: 0.7, color: brown}
  - {center: [9, 1.5], size: [1.2, 0.6], heading_deg: 0, height: 0.7, color: brown}
  - {center: [14.5, 3.5], size: [0.6, 0.6], heading_deg: 45, height: 0.7, color: brown}
  - {center: [20, 2], size: [0.8, 0.8], heading_deg: 10, height: 0.7, color: brown}
  - {center: [2, 12], size: [1, 0.5], heading_deg: 0, height: 0.7, color: brown}
  - {center: [8.5, 11], size: [0.6, 0.6], heading_deg: 30, height: 0.7, color: brown}
  - {center: [15, 12.5], size: [1.5, 0.6], heading_deg: 0, height: 0.7, color: brown}
  - {center: [21.5, 10], size: [0.7, 0.7], heading_deg: 0, height: 0.7, color: brown}
  - {center: [11, 6.6], size: [0.4, 0.4], heading_deg: 0, height: 0.7, color: brown}
landmarks:
  - {at: [16.0, 8.0], facing_deg: -90, radius: 0.1, spacing: 0.3, height: 1.0}
robots:
  - {name: r0, model: p3at, pose: [1.0, 7.0, 0]}
