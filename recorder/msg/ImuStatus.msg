# livgm_msgs/msg/ImuStatus: health of an IMU on a CAN bus as its driver sees it, about once a
# second: the link, the bus's error state, and what was dropped and why.
std_msgs/Header header
string device
bool connected
string bus_state
uint64 samples
uint64 frames
uint64 incomplete_samples
uint64 wrong_length_frames
uint64 unknown_frames
uint64 zero_samples
uint64 flagged_samples
uint64 error_frames
uint64 bus_offs
uint64 restarts
uint64 overflows
uint64 lost_links
uint8 last_status_bits
float64 temperature_c
int64 last_receive_time_ns
string last_error
