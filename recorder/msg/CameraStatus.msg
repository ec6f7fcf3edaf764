# livgm_msgs/msg/CameraStatus: health of a camera as its driver sees it, about once a second,
# with the last frame's raw times so that a later trigger match can be audited.
std_msgs/Header header
string device
bool connected
string trigger_mode
uint64 frames
uint64 completed
uint64 failures
uint64 underruns
uint64 missing_frames
uint64 timeouts
uint64 missing_packet_frames
uint64 aborted
uint64 size_mismatches
uint64 malformed
uint64 missing_packets
uint64 resent_packets
uint64 reconnects
uint32 last_frame_id
int64 last_device_time_ns
int64 last_receive_time_ns
int64 clock_offset_ns
float64 temperature_c
string last_error
# Packets the driver asked the camera to send again (GigE Vision); resent_packets counts those that
# came. Logs written before this field end at last_error.
uint64 resend_requests
