# livgm_msgs/msg/ScanInfo: how one LiDAR scan was assembled, published beside each scan with
# the same stamp (its first point). Lost packets are counted here, never zero-filled into the cloud.
std_msgs/Header header
uint32 points
uint32 packets
uint32 lost_packets
