# The fusion controller as "Vision Sensor and Ultrasonic Sensor Fusion Using Neural Network"
# describes it: processor A reports only what each frame shows (no prediction by odometry),
# and processor C drives by the network and the speed rule alone -- no safety layer, so no door
# guard, no floor memory and no visual sonar. Every key left out keeps its default
# (data/profiles/default.yaml); `sonarvision nav profile diff default paper` lists the changes.
vision:
  predict: false
  floor_scan:
    enabled: false
safety:
  enabled: false
  door_guard_m: 0
  floor_memory_m: 0
