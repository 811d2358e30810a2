// SPDX-License-Identifier: Apache-2.0
// A ROS 1 bag's record structure, checked before rosbag_storage parses it.
// Debian's cpp_common reads a record header's field length without checking
// it against the header (ros::Header::parse), so a crafted bag makes it read
// far past its buffer; the fuzzer found it. This walks the bag format 2.0 as
// rosbag_storage will (every record: header length, fields name=value, data
// length, data; inside every chunk, decompressed, the same) and checks every
// length against what holds it, every field for its '=', the index position
// of the bag header, each chunk info's chunk position and each index entry's
// offset in its chunk: all where a record begins. A bag that passes holds
// nothing rosbag_storage would read out of bounds.
#pragma once

#include <string>

namespace driftlab {

// Throws ConfigError naming the file and the byte offset of the first fault.
void check_ros1_bag_structure(const std::string& path);

}  // namespace driftlab
