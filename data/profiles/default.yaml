# A sonarvision controller profile: every key, with its doc (docs/profiles.md).
vision:
  predict: true  # A moves the last detection by odometry while the landmark is not seen (false: only what each frame shows, as in the paper)
  hold_s: 10  # longest prediction after the last detection (s)
  min_depth_m: 0.05  # a predicted landmark nearer than this is dropped (m)
  landmark_spacing_m: 1.2  # the landmark's circles' spacing, centre to centre (m)
  landmark_radius_m: 0.15  # the circles' radius: a lone circle's depth from its size (m)
  detector:
    h_min: 100  # blue's lowest hue (OpenCV 8-bit HSV, 0..180)
    h_max: 130  # blue's highest hue
    s_min: 120  # lowest saturation
    v_min: 60  # lowest value
    v_max: 255  # highest value
    vanishing_row: -1  # the search band's reference row (px; < 0: the image's middle row)
    band_above_px: 100  # rows searched above the vanishing row (px)
    band_below_px: 30  # rows searched below it (px)
    min_shape_ratio: 0.7  # a circle's bounding box ratio, the paper's eq. (1)
    min_pixels: 600  # a circle's fewest pixels (sets the detection distance)
    max_pixels: 12000  # a circle's most pixels
    min_fill: 0.62  # lowest share of its box a circle fills
    max_fill: 0.92  # highest share
    max_radius_ratio: 1.5  # the pair: the larger radius over the smaller, at most
    max_dy_over_radius: 0.7  # the pair: row difference over the radius, at most
    min_spacing_over_radius: 3  # the pair: spacing over the radius, at least
    max_spacing_over_radius: 10  # the pair: spacing over the radius, at most
  floor_scan:
    enabled: true  # A's visual sonar: the feet of walls, jambs and pillars in each frame
    floor_bgr: [104, 114, 120]  # the floor's colour, [B, G, R] (`landmark floor FRAME` prints a frame's)
    min_gain: 0.85  # the floor's darkest shading, as a gain on floor_bgr
    max_gain: 1  # the floor's brightest shading
    tolerance: 8  # grey levels either side of the shaded colour
    column_step_px: 4  # scan every this many columns (px)
    min_run_px: 3  # consecutive non-floor pixels that make a foot (px)
    max_range_m: 3  # the scan's reach (m)
    learn_floor: false  # learn the floor from each frame's nearest floor instead of floor_bgr and the gains (a webcam: exposure, white balance, shadows)
    learn_rows_px: 6  # learn_floor: the bottom rows the floor is learned from (px)
    chroma_tolerance: 0.045  # learn_floor: the blue and red shares' summed difference a floor pixel keeps
    min_brightness: 0.45  # learn_floor: the darkest floor (a shadow), as a share of the lit floor
    max_brightness: 1.3  # learn_floor: the brightest floor, as a share of the lit floor
sonar:
  window: 5  # B's no-echo filter: the minimum of this many readings (the paper: 5)
  max_reading_age_s: 1  # a transducer whose newest reading is older is invalid (s)
fusion:
  max_range_age_s: 0.7  # C takes B's fix as missing when older than this (s)
  max_landmark_age_s: 0.6  # C takes A's fix as missing when older than this (s)
  range_norm_m: 5  # input encoding: ranges are divided by this (the sonar's reach, m)
  max_abs_uv: 2  # input encoding: the circles' image coordinates are clamped to this
  half_length_m: 0.313  # the robot's half length (m)
  half_width_m: 0.2525  # the robot's half width (m)
speed:
  max_mps: 0.4  # top forward speed (m/s)
  min_mps: 0.06  # slowest forward speed while the path is open (m/s)
  stop_m: 0.15  # stop when the path ahead is this short (m)
  slow_m: 1.2  # full speed from this much path ahead (m)
  turn_slowdown: 0.6  # share of the speed a full-rate turn takes off
  max_turn_radps: 0.75  # the turn rate's limit (rad/s)
  lateral_margin_m: 0.06  # an echo counts as in the path this far beside the body (m)
  corner_margin_m: 0.1  # ... and this far near the front corners (m; at most lateral_margin_m: off)
  corner_zone_m: 0.5  # the corner margin applies this far ahead of the front (m)
  door_slow_m: 2  # slow down for a door seen nearer than this (m)
  door_min_mps: 0.15  # the speed at the door (m/s)
safety:
  enabled: true  # the safety layer under the policy (false: the policy and speed rule alone)
  stop_path_m: 0.1  # refuse forward motion when the path is shorter (plus braking distance, m)
  decel_mps2: 0.6  # braking deceleration (m/s^2)
  turn_margin_m: 0.03  # clearance a turn must keep (m)
  sweep_rad: 0.15  # a turn is checked as the body rotated by this much (rad)
  door_guard_m: 0.35  # door guard: the landmark's door is this wide either side of its centre, and its jambs are solid (m; 0: off)
  camera_forward_m: 0.1  # where the landmark fixes are measured from, ahead of the centre (m)
  door_memory_s: 60  # keep the door guard's jambs this long after the landmark is lost (s; 0: off)
  door_memory_range_m: 3  # ... while they are nearer than this (m)
  escape_after_s: 1  # held still this long, turn in place away from the nearest echo (s; 0: off)
  escape_turn_radps: 0.4  # the escape's turn rate (rad/s)
  arc_reaction_s: 0.2  # arc check: refuse forward motion while turning when the body, driven this long on the arc and braked, would touch an echo or jamb (s; 0: off)
  jamb_echo_cone_rad: 0.3  # a reading with a jamb this near its beam's axis, at its range, is that jamb (rad, half-angle; 0: off)
  jamb_echo_tolerance_m: 0.15  # ... when the range is within this of the jamb's distance (m)
  join_echoes_m: 0.3  # echo joins: two neighbouring beams' readings shorter than this are one thing spanning them (m; 0: off)
  join_gap_m: 0.2  # ... when their points lie at most this far apart (m)
  floor_memory_m: 4  # floor memory: keep A's visual-sonar feet until seen again or this much farther driven; solid while no door is known (m; 0: off)
  floor_range_m: 1.5  # ... those within this far of the robot's centre (m)
teacher:
  landmark_gain: 1.5  # rule 1: turn per radian of heading error to the door's axis
  landmark_repulsion: 0.5  # rule 1: share of rule 2's repulsion added to the axis steering
  axis_gain: 1.2  # rule 1: approach angle per metre off the axis (rad/m, atan'd)
  max_approach_rad: 0.4  # rule 1: steepest approach to the axis (rad)
  circle_height_above_camera_m: 0.3  # rule 1: the circles' height above the camera (m)
  centre_gain: 0.3  # rule 2: turn per metre of side-range difference (rad/s/m)
  centre_max_radps: 0.12  # rule 2: the centring turn's limit (rad/s)
  side_cap_m: 1.5  # rule 2: side ranges capped at this (m)
  avoid_m: 1.8  # rule 2: echo points nearer than this ahead push the robot away (m)
  block_m: 0.6  # rule 2: a path shorter than this is blocked: go round (m)
  gap_cap_m: 2  # going round: ranges capped at this when scoring directions (m)
  gap_turn_cost: 0.6  # going round: metres of range one radian of turning is worth
  gap_gain: 0.8  # going round: turn per radian toward the chosen direction
  gap_room_weight: 1  # going round: bonus per metre of room beside, on that side
  avoid_gain: 0.8  # rule 2: turn per unit of repulsion (rad/s)
  turn_in_place_m: 0.25  # below this path, turn at the full rate (m)
  wall_margin_m: 0.6  # rule 1: something this much nearer than the landmark's wall is an obstacle (m)
  side_guard_m: 0.4  # no turn toward a +-50/+-90 deg reading shorter than this (m)
  max_turn_radps: 0.4  # the teacher's turn limit (rad/s)
  door_max_turn_radps: 0.75  # the limit while following the door's axis (rad/s)
