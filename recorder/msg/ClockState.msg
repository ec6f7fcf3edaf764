# livgm_msgs/msg/ClockState: one device clock mapped onto rig time,
# rig = device + offset_ns + (device - reference_device_ns) * drift_ppm * 1e-6.
string name
bool valid
int64 offset_ns
int64 reference_device_ns
float64 drift_ppm
# 1 sigma of the offset at reference_device_ns; -1 while fewer than three windows
float64 uncertainty_ns
uint64 pairs
uint64 outliers
uint64 resets
