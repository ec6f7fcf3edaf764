# The handheld rig with a real Livox Avia on its Ethernet port.
#
# Avia factory addressing: the device has a static IP 192.168.1.1XX (XX = the last two digits
# of its serial number) and talks to a host in 192.168.1.0/24. Give the rig's Ethernet port
# an address there, e.g. 192.168.1.50/24 (see hw/ for the wiring and network set-up).
#
# PLACEHOLDERS: the extrinsics below are NOT calibrated values. They are the nominal mounting
# of the rig drawing and must be replaced by a calibration before mapping results are trusted.
rig: avia
description: Handheld rig, Livox Avia over Ethernet (Livox SDK 1)

lidars:
  - name: avia
    driver: livox
    topic_prefix: /livox              # /livox/lidar, /livox/imu, /livox/status
    frame_id: livox_frame
    # The 15-character code on the device's label (serial number + one digit). Left empty,
    # the driver connects to the first Avia it hears and says so in the log.
    broadcast_code: ""
    host_ip: ""                       # empty: the local address in the Avia's subnet
    discovery_port: 55000             # the Livox SDK 1 discovery port
    return_mode: single               # single | strongest | dual | triple
    imu: true                         # the built-in BMI088 at 200 Hz on /livox/imu
    imu_frame_id: livox_imu
    scan_period_ms: 100
    # PLACEHOLDER: body <- LiDAR, nominal mounting, not calibrated.
    extrinsic: {translation: [0.0, 0.0, 0.0], rotation_rpy_deg: [0.0, 0.0, 0.0]}

imus:
  # The rig's external IMU, a Bosch MM7.10 on the CAN bus (SocketCAN can0, 1 Mbit/s; the bitrate
  # is set where the interface is brought up, by systemd-networkd's [CAN] BitRate=).
  # PLACEHOLDERS: the IDs, rate and scaling are the MM7.10 defaults of the Bosch documentation
  # (shared notes §4); IDs, bitrate and rate are per-order settings of each unit, so check its
  # calibration sheet. The noise densities and the extrinsic are nominal, not measured.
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
      protocol: mm7.10                # mm7.10 | mm5.10
      ids: [0x174, 0x178, 0x17C]      # yaw rate + ay, roll rate + ax, pitch rate + az
      gyro_axes: [-roll, pitch, yaw]  # x, y, z of frame_id; the Bosch ROS driver negates roll
      accel_axes: [ax, ay, az]
      lost_after_periods: 3
