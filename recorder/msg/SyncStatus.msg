# livgm_msgs/msg/SyncStatus: the sync service's state, about once a second.
std_msgs/Header header
livgm_msgs/ClockState[] clocks
# generated edges (camera trigger, PPS) and the GPRMC sentences beside the PPS
bool realtime_priority
uint64 trigger_edges
uint64 pps_edges
uint64 nmea_sentences
uint64 missed_edges
int64 last_lateness_ns
int64 max_lateness_ns
uint64 captured_edges
# camera frames matched to the trigger edge that exposed them, and those left with a fallback stamp
uint64 frames_matched
uint64 frames_unmatched
# PTP through ptp4l's management socket
bool ptp_enabled
bool ptp_reachable
string ptp_port_state
bool ptp_master_present
int64 ptp_offset_ns
int64 ptp_path_delay_ns
string last_error
