# The paper's Device I: a RealSense L515 (its depth as the LiDAR, its rolling-shutter colour
# camera) with the rig's CAN IMU, on the handheld rig's computer. No librealsense: the L515 is
# read through the kernel's uvcvideo driver and V4L2 (drivers/l515), the IMU through SocketCAN.
#
# The L515 is found by its USB id (8086:0b64) in /sys/class/video4linux: the depth stream is
# the node that offers Z16, the colour stream the one that offers YUYV. udev/99-livgm.rules
# also names them /dev/l515-depth and /dev/l515-color; put those under `device:` to pin the
# nodes, and `serial:` to pick one camera of several (its USB serial: `udevadm info
# /dev/l515-depth | grep ID_SERIAL_SHORT`). The user needs the 'video' group.
#
# PLACEHOLDERS: the intrinsics are nominal values for the two modes, NOT this unit's factory
# calibration (the L515 keeps that in its own flash, which only librealsense reads); the
# extrinsics are the nominal mounting. Calibrate before mapping results are trusted.
rig: l515
description: Handheld rig, RealSense L515 over USB 3 (V4L2) and a Bosch MM7.10 on CAN

imus:
  # As in hw/rigs/avia.yaml: a Bosch MM7.10 on can0 at 1 Mbit/s, its per-order IDs to be checked.
  - name: imu
    driver: canimu
    topic: /imu/data                  # and /imu/status
    frame_id: imu
    rate_hz: 100
    gyro_noise_density: 0.00016       # PLACEHOLDER, rad/s/sqrt(Hz)
    accel_noise_density: 0.0016       # PLACEHOLDER, m/s^2/sqrt(Hz)
    extrinsic: {translation: [0.0, 0.0, 0.0], rotation_rpy_deg: [0.0, 0.0, 0.0]}  # PLACEHOLDER
    can:
      interface: can0
      bitrate: 1000000
      protocol: mm7.10
      ids: [0x174, 0x178, 0x17C]      # PLACEHOLDER: the unit's calibration sheet says
      gyro_axes: [-roll, pitch, yaw]
      accel_axes: [ax, ay, az]
      lost_after_periods: 3

cameras:
  # Depth: 1024 x 768 (or 640 x 480, 320 x 240), Z16 in 0.25 mm counts, published as 16UC1 mm.
  - name: l515_depth
    driver: l515
    topic_prefix: /l515/depth        # /l515/depth/image_raw, camera_info, status
    frame_id: l515_depth
    width: 1024
    height: 768
    rate_hz: 30
    encoding: 16UC1
    max_range_m: 9
    intrinsics: [735.0, 735.0, 512.0, 384.0]   # PLACEHOLDER
    distortion: [0, 0, 0, 0, 0]                # PLACEHOLDER
    extrinsic: {translation: [0.08, 0.03, -0.08], rotation_rpy_deg: [0, 0, 0]}  # PLACEHOLDER
    l515:
      device: auto                   # or /dev/l515-depth
      serial: ""                     # empty: the first L515 found
      buffers: 4
      lost_after_s: 1
  # Colour: 1280 x 720 (or 1920 x 1080, 960 x 540), YUYV, published as rgb8; rolling shutter.
  - name: l515_color
    driver: l515
    topic_prefix: /l515/color
    frame_id: l515_color
    width: 1280
    height: 720
    rate_hz: 30
    encoding: rgb8
    shutter: rolling
    line_time_us: 20                 # PLACEHOLDER: the sensor's row readout time is not published
    intrinsics: [900.0, 900.0, 640.0, 360.0]   # PLACEHOLDER
    distortion: [0, 0, 0, 0, 0]                # PLACEHOLDER
    extrinsic: {translation: [0.08, 0.045, -0.08], rotation_rpy_deg: [0, 0, 0]}  # PLACEHOLDER
    l515:
      device: auto                   # or /dev/l515-color
      serial: ""
      buffers: 4
      lost_after_s: 1
