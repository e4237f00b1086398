# The default controller for a camera whose exposure, white balance and light change: a cheap
# webcam (`nav run --webcam`, `docs/camera-model.md`) or a real robot's camera on a floor of
# unknown colour. Processor A's visual sonar learns the floor from each frame's nearest floor
# (vision.floor_scan.learn_floor) instead of the fixed colour bounds. Every key left out keeps
# its default (data/profiles/default.yaml); `sonarvision nav profile diff default webcam` lists
# the changes.
vision:
  floor_scan:
    learn_floor: true
