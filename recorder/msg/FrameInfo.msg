# livgm_msgs/msg/FrameInfo: the raw times of one camera frame, published beside each image with
# the same stamp, so that a later match of frames to trigger edges can be audited frame by frame.
std_msgs/Header header
uint32 frame_id
int64 device_time_ns
int64 first_packet_time_ns
int64 clock_offset_ns
# On the hardware trigger: true when the stamp is the rig time of the trigger edge that exposed
# the frame (trigger_sequence, as on /sync/trigger); false: the clock model's stamp (a fallback).
bool trigger_matched
uint32 trigger_sequence
